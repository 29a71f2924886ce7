// The state of a sweep folder, kept by the one process that hands out points: it holds the
// folder's lock (one sweep per folder at a time), checks or writes DIR/sweep.json, reads the
// records of the points finished by earlier runs, picks each point's warm-start neighbour,
// and rewrites DIR/sweep.csv (atomically) from the records.
#pragma once

#include <chrono>
#include <optional>
#include <vector>

#include "apps/sweep_plan.h"
#include "apps/sweep_record.h"

namespace lobatto {

class SweepLedger {
 public:
  // Throws InputError when another sweep holds the folder or its sweep.json differs.
  explicit SweepLedger(const SweepPlan& plan);
  ~SweepLedger();
  SweepLedger(const SweepLedger&) = delete;
  SweepLedger& operator=(const SweepLedger&) = delete;

  size_t total() const { return plan_.points.size(); }
  size_t skipped() const { return skipped_; }  // final before this run
  // The points to solve, in grid order: those without a final record.
  std::vector<size_t> todo() const;
  // The nearest point (in grid-index space) that has converged, if any.
  std::optional<size_t> neighbour_for(size_t i) const;
  // Which of the points waiting to be handed out goes next (an index into `waiting`): the first
  // in grid order whose nearest converged point is nearer than every running one (ties as
  // neighbour_for breaks them: to the earlier point), so that a point does not start from afar
  // while the neighbour it would choose is still being solved (among the first kPickWindow
  // waiting; none qualifying, the one with the nearest converged point, else the first).
  size_t pick(const std::vector<size_t>& waiting, const std::vector<size_t>& running) const;
  static constexpr size_t kPickWindow = 64;
  // Stores point i's record; sweep.csv is rewritten at most once a second (and by flush()).
  void record(size_t i, PointRecord r);
  void flush();
  // Done: a final record, or any record made by this run (a crash is done for this run).
  size_t done() const;
  size_t failed() const;  // done and not converged

  bool all_converged() const;

 private:
  const SweepPlan& plan_;
  int lock_fd_ = -1;
  std::vector<std::optional<PointRecord>> records_;
  std::vector<bool> fresh_;  // recorded by this run
  size_t skipped_ = 0;
  std::chrono::steady_clock::time_point last_csv_{};
  bool csv_pending_ = false;
};

}  // namespace lobatto
