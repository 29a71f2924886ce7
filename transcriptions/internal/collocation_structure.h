// The sparsity structure of a collocation NLP: which Jacobian and Hessian entries each segment,
// node point and endpoint block writes, numbered so that the passes stream most of them.
// Internal to transcriptions/ (CollocationNlp).
#pragma once

#include <unordered_map>
#include <utility>
#include <vector>

#include "transcriptions/collocation_scheme.h"
#include "transcriptions/internal/phase_layout.h"

namespace lobatto::collocation {

// Numbers the entries of the NLP's Jacobian (row, column) and Hessian (lower triangle) in order of
// first request, appending them to the NLP's structure arrays.
class SparsityBuilder {
 public:
  SparsityBuilder(std::vector<int>& jac_rows, std::vector<int>& jac_cols, std::vector<int>& hess_rows,
                  std::vector<int>& hess_cols)
      : jac_rows_(jac_rows), jac_cols_(jac_cols), hess_rows_(hess_rows), hess_cols_(hess_cols) {}
  int jacobian_entry(int row, int col);
  int hessian_entry(int a, int b);  // either order
  int hessian_entries() const { return static_cast<int>(hess_rows_.size()); }

  struct PairHash {
    size_t operator()(const std::pair<int, int>& p) const {
      return std::hash<long long>()((static_cast<long long>(p.first) << 32) ^ p.second);
    }
  };

 private:
  std::vector<int>&jac_rows_, &jac_cols_, &hess_rows_, &hess_cols_;
  std::unordered_map<std::pair<int, int>, int, PairHash> jac_map_, hess_map_;
};

// Where a phase's blocks write.
struct PhaseStructure {
  // [s][(defect * nx + r) * nv + v] -> the Jacobian entry of defect row r's derivative by local
  // variable v (-1: structurally zero), and the same for the collocation points' path rows.
  std::vector<std::vector<int>> defect_jidx, cpath_jidx;
  // A segment's defect Jacobian entries are numbered consecutively, in the order of its row-major
  // (defect, state, v) blocks: defect_first[s] is the first, and its pattern (shared by segments
  // of one scheme: defect_patterns[defect_pattern_of[s]]) their positions in the blocks, so the
  // pass writes them in sequence. -1: numbered otherwise, written through defect_jidx.
  std::vector<int> defect_first, defect_pattern_of;
  std::vector<std::vector<int>> defect_patterns;
  const std::vector<int>& defect_pattern(int s) const { return defect_patterns[defect_pattern_of[s]]; }
  // Per segment, the terms of its Hessian block (lower triangle) that no other segment of the
  // phase adds to (own) and the others (shared): with several threads a segment adds its own
  // terms itself and leaves the shared ones for the sum in segment order after the sweep.
  struct HessianTerm {
    int at;     // in the segment's column-major nv x nv block
    int entry;  // in the NLP's Hessian values
  };
  std::vector<std::vector<HessianTerm>> seg_hown, seg_hshared;
  // Most of a segment's own terms are one run of consecutive Hessian entries, in the order of the
  // block's lower triangle, copied from the block's stretches of consecutive positions (Span: n
  // values from at on), with a pattern of stretches that segments alike share. seg_hown holds the
  // others (entries that existed before, e.g. parameters' of an earlier phase).
  struct Span {
    int at, n;
    bool operator==(const Span&) const = default;
  };
  struct OwnRun {
    int pattern = -1, first = 0, count = 0;
  };
  std::vector<OwnRun> seg_own_run;
  std::vector<std::vector<Span>> own_patterns;
  // Node points with path constraints, over their variables [X U t0 tf p] (point_vars): the
  // Jacobian entries [path * w + a] and the Hessian entries [a * w + b], b <= a.
  std::vector<std::vector<int>> npath_jidx, point_hidx;
  // [s][i * nv + v] -> the Jacobian entry of integral constraint i's derivative by segment s's
  // local variable v (-1: structurally zero). Segments share entries (the points between them,
  // the times): they are added, in segment order.
  std::vector<std::vector<int>> integral_jidx;
  // Each of those entries once, with its row and column: a scaled pass scales the sum of the
  // segments' shares, as the unscaled entry times its factors.
  struct Entry {
    int entry, row, col;
  };
  std::vector<Entry> integral_entries;
};

// Numbers a phase's entries: its segments' defect and path blocks, their Hessian blocks, then its
// node points' path constraints.
PhaseStructure number_phase_entries(const PhaseLayout& layout, SparsityBuilder& entries);

// The ranges [first, end) of [0, size) outside the given ranges.
std::vector<std::pair<int, int>> complement_ranges(int size, const std::vector<std::pair<int, int>>& ranges);

}  // namespace lobatto::collocation
