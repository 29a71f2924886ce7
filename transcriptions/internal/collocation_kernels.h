// The small dense kernels of CollocationNlp's chain rule (transcriptions/collocation_nlp.cpp),
// each beside a plain reference implementation that tests/test_collocation_kernels.cpp checks it
// against. Internal: not part of the library's interface.
//
// The fast kernels' order of operations fixes the last bits of every NLP's derivatives (and so of
// its solutions): keep it unless such a change is meant.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstring>
#include <utility>
#include <vector>

#include "transcriptions/internal/invariants.h"

// Hidden: not exported from liblobatto.so, so calls between the kernels bind directly (no PLT),
// as when they were file-local to collocation_nlp.cpp.
#pragma GCC visibility push(hidden)
namespace lobatto::kernels {

// g = G^T w for a point's G (nq x m): a few dozen numbers, below what a general product pays off.
inline void transposed_times(const Eigen::MatrixXd& G, const Eigen::VectorXd& w, Eigen::VectorXd& g) {
  const int nq = static_cast<int>(G.rows()), m = static_cast<int>(G.cols());
  g.resize(m);
  for (int c = 0; c < m; ++c) {
    const double* col = G.data() + static_cast<size_t>(c) * nq;
    double sum = 0;
    for (int q = 0; q < nq; ++q) sum += col[q] * w[q];
    g[c] = sum;
  }
}

// Kernels whose loops run over a problem's input or output count are compiled for each count up
// to 16 (the loops then unrolled, their sums in registers) and picked from a table at run time;
// entry 0 is the instance for any count. In instance_table(make), make.template operator()<D>()
// returns the instance for D.
template <class Make, int... D>
constexpr auto instances_of(Make make, std::integer_sequence<int, D...>) {
  return std::array{make.template operator()<0>(), make.template operator()<D + 1>()...};
}
template <class Make>
constexpr auto instance_table(Make make) {
  return instances_of(make, std::make_integer_sequence<int, 16>{});
}

// H = sum_q w_q H_q (m x m, column-major, both triangles) from the packed Hessians Hp (nq lower
// triangles of m(m+1)/2, row by row: SmoothFunction::hessians_packed). With m a compile-time
// constant M the sum stays in registers and the unpacking is unrolled: instances for m <= 16.
// The instance for any m (M = 0) sums in scratch, the caller's, resized to m(m+1)/2.
template <int M>
void weighted_hessian_of(const double* __restrict Hp, const double* w, int nq, int m_rt, double* __restrict H,
                         [[maybe_unused]] std::vector<double>& scratch) {
  const int m = M > 0 ? M : m_rt;
  const int np = m * (m + 1) / 2;
  constexpr int kFixed = M * (M + 1) / 2;
  double fixed[M > 0 ? kFixed : 1];
  double* __restrict sum = fixed;
  if constexpr (M == 0) {
    scratch.resize(np);
    sum = scratch.data();
  }
  std::fill(sum, sum + np, 0.0);
  for (int q = 0; q < nq; ++q) {
    const double wq = w[q];
    if (wq == 0.0) continue;
    const double* __restrict h = Hp + static_cast<size_t>(q) * np;
    for (int k = 0; k < np; ++k) sum[k] += wq * h[k];
  }
  for (int a = 0, k = 0; a < m; ++a)
    for (int b = 0; b <= a; ++b, ++k) H[a * m + b] = H[b * m + a] = sum[k];
}
inline constexpr auto kWeightedHessian = instance_table([]<int M>() { return &weighted_hessian_of<M>; });
// weighted_hessian_of for a run-time m; H holds m x m. scratch is used for m > 16 only.
inline void weighted_hessian(const double* Hp, const double* w, int nq, int m, double* H,
                             std::vector<double>& scratch) {
  kWeightedHessian[m < static_cast<int>(kWeightedHessian.size()) ? m : 0](Hp, w, nq, m, H, scratch);
}

// Explicit vectors (GCC's and clang's vector extensions) for the chain's short loops below.
// (Spelled out per width: GCC drops vector_size on a dependent alias template, silently.)
template <int W>
struct VecOf;
template <>
struct VecOf<8> {
  typedef double type __attribute__((vector_size(64)));
};
template <>
struct VecOf<4> {
  typedef double type __attribute__((vector_size(32)));
};
template <>
struct VecOf<1> {
  typedef double type;
};
template <int W>
using Vec = typename VecOf<W>::type;
static_assert(sizeof(Vec<8>) == 8 * sizeof(double) && sizeof(Vec<4>) == 4 * sizeof(double));
// Vectors move by reference only: passed or returned by value they change the calling convention
// with the instruction set (GCC's -Wpsabi, in the build without -march=native).
template <int W>
void load(Vec<W>& v, const double* p) {
  std::memcpy(&v, p, sizeof v);
}
template <int W>
void store(double* p, const Vec<W>& v) {
  std::memcpy(p, &v, sizeof v);
}

// out (rows x nv, row-major) = A Z with A (rows x depth) column-major of leading dimension lda
// and Z the first depth rows of a row-major matrix with nv columns. The chain's products are
// small (7 x 7 times 7 x 44 for the lunar problem): each output entry is summed in registers over
// the short depth (a state count, a compile-time constant: instances for up to 16 states, a loop
// beyond), on explicit vectors along the entries, two rows at a time. Eigen's product packs its
// operands first, which costs more at these sizes.
constexpr int kMaxDepth = 48;  // depth is a state count: below the 48 inputs AD is compiled for
// o[r * nv + b + l] = sum_k c[r][k] Z[k nv + b + l] for r < R, l < W.
template <int R, int W, int D>
void combine_rows(const double (&c)[2][D], const double* __restrict Z, int depth, int nv, int b,
                  double* __restrict o) {
  Vec<W> s[R]{};
  for (int k = 0; k < depth; ++k) {
    Vec<W> z;
    load<W>(z, Z + static_cast<size_t>(k) * nv + b);
    for (int r = 0; r < R; ++r) s[r] += c[r][k] * z;
  }
  for (int r = 0; r < R; ++r) store<W>(o + static_cast<size_t>(r) * nv + b, s[r]);
}
// Two rows at a time, as add_lower_xty below: each Z vector loaded serves two rows.
template <int R, int D>
void combine_rows(const double (&c)[2][D], const double* __restrict Z, int depth, int nv,
                  double* __restrict o) {
  int b = 0;
  for (; b + 8 <= nv; b += 8) combine_rows<R, 8>(c, Z, depth, nv, b, o);
  if (b + 4 <= nv) combine_rows<R, 4>(c, Z, depth, nv, b, o), b += 4;
  for (; b < nv; ++b) combine_rows<R, 1>(c, Z, depth, nv, b, o);
}
template <int D>
void row_combination(const double* A, int lda, int rows, int depth_rt, const double* __restrict Z, int nv,
                     double* __restrict out) {
  constexpr int kDepth = D > 0 ? D : kMaxDepth;
  const int depth = D > 0 ? D : depth_rt;
  double c[2][kDepth];  // local: the stores to out cannot alias it
  int r = 0;
  for (; r + 2 <= rows; r += 2) {
    for (int l = 0; l < depth; ++l)
      c[0][l] = A[r + static_cast<size_t>(l) * lda], c[1][l] = A[r + 1 + static_cast<size_t>(l) * lda];
    combine_rows<2>(c, Z, depth, nv, out + static_cast<size_t>(r) * nv);
  }
  if (r < rows) {
    for (int l = 0; l < depth; ++l) c[0][l] = A[r + static_cast<size_t>(l) * lda];
    combine_rows<1>(c, Z, depth, nv, out + static_cast<size_t>(r) * nv);
  }
}

// H (n x n, column-major) += X^T Y for X, Y (depth x n, row-major), on the lower triangle (and
// the few entries above it that keep each column's loop on whole vectors). Two columns at a time
// on explicit vectors, so that each X vector loaded serves two sums: the compiler's own
// vectorisation of the one-column loop was bound by its loads.
// h[c * n + a + l] += sum_k X[k n + a + l] y[c][k] for c < 2, l < W.
template <int W, int D>
void add_two_columns(const double* __restrict X, const double (&y)[2][D], int depth, int n, int a,
                     double* __restrict h) {
  Vec<W> s0{}, s1{};
  for (int k = 0; k < depth; ++k) {
    Vec<W> x;
    load<W>(x, X + static_cast<size_t>(k) * n + a);
    s0 += x * y[0][k];
    s1 += x * y[1][k];
  }
  Vec<W> h0, h1;
  load<W>(h0, h + a);
  load<W>(h1, h + n + a);
  h0 += s0;
  h1 += s1;
  store<W>(h + a, h0);
  store<W>(h + n + a, h1);
}
template <int D>
void add_lower_xty(const double* __restrict X, const double* __restrict Y, int depth_rt, int n,
                   double* __restrict H) {
  constexpr int kDepth = D > 0 ? D : kMaxDepth;
  const int depth = D > 0 ? D : depth_rt;
  double y[2][kDepth];  // local: the stores to H cannot alias it
  int b = 0;
  for (; b + 2 <= n; b += 2) {
    for (int k = 0; k < depth; ++k)
      y[0][k] = Y[static_cast<size_t>(k) * n + b], y[1][k] = Y[static_cast<size_t>(k) * n + b + 1];
    double* h = H + static_cast<size_t>(b) * n;
    int a = b & ~7;
    for (; a + 8 <= n; a += 8) add_two_columns<8>(X, y, depth, n, a, h);
    if (a + 4 <= n) add_two_columns<4>(X, y, depth, n, a, h), a += 4;
    for (; a < n; ++a) add_two_columns<1>(X, y, depth, n, a, h);
  }
  if (b < n) {  // the last column of an odd n
    double* h = H + static_cast<size_t>(b) * n;
    for (int k = 0; k < depth; ++k) y[0][k] = Y[static_cast<size_t>(k) * n + b];
    for (int a = b & ~7; a < n; ++a) {
      double sum = 0;
      for (int k = 0; k < depth; ++k) sum += X[static_cast<size_t>(k) * n + a] * y[0][k];
      h[a] += sum;
    }
  }
}

inline constexpr auto kRowCombination = instance_table([]<int D>() { return &row_combination<D>; });
inline constexpr auto kAddLowerXty = instance_table([]<int D>() { return &add_lower_xty<D>; });
// row_combination<D> for a run-time depth (at most kMaxDepth).
inline void row_combination(const double* A, int lda, int rows, int depth, const double* Z, int nv,
                            double* out) {
  LOBATTO_INVARIANT(depth <= kMaxDepth && rows <= lda, "row_combination's depth and leading dimension");
  kRowCombination[depth < static_cast<int>(kRowCombination.size()) ? depth : 0](A, lda, rows, depth, Z, nv,
                                                                                out);
}
// add_lower_xty<D> for a run-time depth (at most kMaxDepth).
inline void add_lower_xty(const double* X, const double* Y, int depth, int n, double* H) {
  LOBATTO_INVARIANT(depth <= kMaxDepth, "add_lower_xty's depth");
  kAddLowerXty[depth < static_cast<int>(kAddLowerXty.size()) ? depth : 0](X, Y, depth, n, H);
}

// Plain implementations of the kernels above, the tests' yardstick: obviously correct, not fast.
// Their sums run in another order than the kernels', so they agree to rounding, not bit for bit.
namespace reference {

// g[c] = sum_q G(q, c) w[q].
inline void transposed_times(const Eigen::MatrixXd& G, const Eigen::VectorXd& w, Eigen::VectorXd& g) {
  g.setZero(G.cols());
  for (int c = 0; c < G.cols(); ++c)
    for (int q = 0; q < G.rows(); ++q) g[c] += G(q, c) * w[q];
}

// H(a, b) = H(b, a) = sum_q w[q] Hp[q][a (a + 1) / 2 + b] for a >= b (H column-major, m x m).
inline void weighted_hessian(const double* Hp, const double* w, int nq, int m, double* H) {
  const int np = m * (m + 1) / 2;
  for (int a = 0; a < m; ++a)
    for (int b = 0; b <= a; ++b) {
      double sum = 0;
      for (int q = 0; q < nq; ++q) sum += w[q] * Hp[static_cast<size_t>(q) * np + a * (a + 1) / 2 + b];
      H[a * m + b] = H[b * m + a] = sum;
    }
}

// out[r][b] = sum_l A[r + l lda] Z[l][b] (out rows x nv and Z depth x nv row-major).
inline void row_combination(const double* A, int lda, int rows, int depth, const double* Z, int nv,
                            double* out) {
  LOBATTO_INVARIANT(depth <= kMaxDepth && rows <= lda, "row_combination's depth and leading dimension");
  for (int r = 0; r < rows; ++r)
    for (int b = 0; b < nv; ++b) {
      double sum = 0;
      for (int l = 0; l < depth; ++l)
        sum += A[r + static_cast<size_t>(l) * lda] * Z[static_cast<size_t>(l) * nv + b];
      out[static_cast<size_t>(r) * nv + b] = sum;
    }
}

// H[c n + a] += sum_k X[k][a] Y[k][c] for a >= c (H n x n column-major, X and Y depth x n
// row-major): the lower triangle, which is what the kernel promises.
inline void add_lower_xty(const double* X, const double* Y, int depth, int n, double* H) {
  LOBATTO_INVARIANT(depth <= kMaxDepth, "add_lower_xty's depth");
  for (int c = 0; c < n; ++c)
    for (int a = c; a < n; ++a) {
      double sum = 0;
      for (int k = 0; k < depth; ++k)
        sum += X[static_cast<size_t>(k) * n + a] * Y[static_cast<size_t>(k) * n + c];
      H[static_cast<size_t>(c) * n + a] += sum;
    }
}

}  // namespace reference
}  // namespace lobatto::kernels
#pragma GCC visibility pop
