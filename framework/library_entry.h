// A problem of the library of published problems (docs/problem-library.md): on the problem's
// default mesh for each transcription, the solve reaches Problem::published_value() within these
// bounds. tests/test_problem_library.cpp asserts it; `lobatto bench --problems all` measures it.
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace lobatto {

struct LibraryEntry {
  // Reached when |J - J*| <= absolute + relative |J*|.
  double relative = 0;
  double absolute = 0;
  // A looser (or tighter) relative bound for one transcription, where its default mesh resolves
  // the optimum differently; the reason belongs beside it in the problem's file.
  std::map<std::string, double> relative_for = {};
  // The back ends that reach it too, each on every transcription (Ipopt always).
  std::vector<std::string> solvers = {"ipopt"};
  // Another reference for one transcription: where the published value is discrete (one mesh of
  // one scheme, matched by that transcription), the others are held to the converged value.
  std::map<std::string, double> reference_for = {};

  double reference(const std::string& transcription, double published) const {
    auto it = reference_for.find(transcription);
    return it == reference_for.end() ? published : it->second;
  }

  double relative_bound(const std::string& transcription) const {
    auto it = relative_for.find(transcription);
    return it == relative_for.end() ? relative : it->second;
  }
  // Within the bounds of this transcription's reference (`published`, or its reference_for).
  bool reached(double value, double published, const std::string& transcription) const {
    const double r = reference(transcription, published);
    return std::abs(value - r) <= absolute + relative_bound(transcription) * std::abs(r);
  }
};

}  // namespace lobatto
