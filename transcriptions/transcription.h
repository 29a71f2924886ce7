// The transcription interface: Problem -> sparse NLP, and an NLP point -> Trajectory.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "framework/multipliers.h"
#include "framework/nlp.h"
#include "framework/problem.h"
#include "framework/trajectory.h"

namespace lobatto {

// An NLP that knows the problem it came from.
class TranscribedNlp : public Nlp {
 public:
  virtual std::vector<double> initial_point() const = 0;
  virtual void set_initial_point(const Trajectory& guess) = 0;
  virtual Trajectory trajectory(const double* x) const = 0;
  virtual std::vector<int> segments() const = 0;  // per phase
  // Sets each phase's costates and Hamiltonian from the multipliers at x, where the transcription
  // has a rule for them (the default has none and leaves them empty).
  virtual void add_costates(const double* /*x*/, const double* /*lambda*/, Trajectory& /*trajectory*/) const {
  }
  // Whether constraint row j is a defect (a discretised x' = f), whose multipliers become the
  // costates, rather than a boundary, path or link row.
  virtual bool is_defect(int /*j*/) const { return false; }
  // Where row j and variable i sit, so that multipliers can be carried to another mesh
  // (framework/multipliers.h); the default: rows and variables of the whole problem, by name.
  virtual MultiplierPlace constraint_place(int /*j*/) const { return {}; }
  virtual MultiplierPlace variable_place(int /*i*/) const { return {}; }

  // Typical magnitude of each variable; for each constraint the magnitude of the state it
  // measures (defects) or 0. The automatic scaling starts from these.
  std::vector<double> variable_scale_hint;
  std::vector<double> constraint_scale_hint;

  // Threads for the per-point function and derivative evaluations (0: one per hardware thread).
  // With more than one, the problem's functions are called concurrently, so they must not
  // modify shared state (functors built from const members, as every registered problem is).
  int threads = 1;
};

class Transcription {
 public:
  virtual ~Transcription() = default;
  virtual std::unique_ptr<TranscribedNlp> transcribe(const Problem& problem) const = 0;
  virtual int order() const = 0;  // order of accuracy at segment ends
  // A transcription of a degree per segment (Phase::segment_degrees): the default degree; 0 for
  // one of a fixed degree.
  virtual int default_degree() const { return 0; }
};

}  // namespace lobatto
