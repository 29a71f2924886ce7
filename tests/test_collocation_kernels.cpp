// The chain rule's kernels (transcriptions/internal/collocation_kernels.h) against their plain
// reference implementations, on random inputs at every size the dispatch tables instantiate
// (1..16), the general instance's sizes beyond (up to kMaxDepth), and widths that run each of the
// 8-, 4- and 1-wide vector tails. The kernels sum in another order than the references, so entries
// agree to 1e-13 of the sum of their terms' magnitudes (the reference on the inputs' magnitudes).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "transcriptions/internal/collocation_kernels.h"

using namespace lobatto;

namespace {

// Depths (state counts) and input counts: every instance of the tables, then the general one's.
std::vector<int> table_sizes() {
  std::vector<int> s;
  for (int d = 1; d <= 16; ++d) s.push_back(d);
  for (int d : {17, 23, kernels::kMaxDepth}) s.push_back(d);
  return s;
}
// Widths along the vectors: 8-wide blocks, a 4-wide one, 1-wide tails, odd and even.
const std::vector<int> kWidths = {1, 2, 3, 4, 5, 7, 8, 9, 12, 15, 16, 17, 31, 44};

constexpr double kTolerance = 1e-13;
constexpr double kGuard = -12345.0;  // beyond the outputs: must stay as it is

std::vector<double> random_values(std::mt19937_64& rng, size_t n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(n);
  for (double& x : v) x = u(rng);
  return v;
}
std::vector<double> magnitudes(std::vector<double> v) {
  for (double& x : v) x = std::abs(x);
  return v;
}

// Whether got[i] is within kTolerance * scale[i] of want[i] for every i; the first miss is
// reported with what (the case) and its index.
bool all_close(const double* got, const double* want, const double* scale, size_t n,
               const std::string& what) {
  for (size_t i = 0; i < n; ++i)
    if (!(std::abs(got[i] - want[i]) <= kTolerance * scale[i])) {
      ADD_FAILURE() << what << ": entry " << i << " is " << got[i] << ", the reference " << want[i];
      return false;
    }
  return true;
}

std::string describe(std::initializer_list<std::pair<const char*, int>> sizes) {
  std::ostringstream s;
  for (const auto& [name, v] : sizes) s << name << "=" << v << " ";
  return s.str();
}

}  // namespace

TEST(CollocationKernels, TransposedTimesMatchesReference) {
  std::mt19937_64 rng(1);
  int cases = 0;
  for (int nq : {1, 2, 3, 7, 8, 9, 16, 17})
    for (int m : table_sizes()) {
      const std::vector<double> g = random_values(rng, static_cast<size_t>(nq) * m),
                                v = random_values(rng, nq);
      const Eigen::MatrixXd G = Eigen::Map<const Eigen::MatrixXd>(g.data(), nq, m);
      const Eigen::VectorXd w = Eigen::Map<const Eigen::VectorXd>(v.data(), nq);
      Eigen::VectorXd got, want, scale;
      kernels::transposed_times(G, w, got);
      kernels::reference::transposed_times(G, w, want);
      kernels::reference::transposed_times(G.cwiseAbs(), w.cwiseAbs(), scale);
      ASSERT_EQ(got.size(), m);
      ASSERT_TRUE(all_close(got.data(), want.data(), scale.data(), m, describe({{"nq", nq}, {"m", m}})));
      ++cases;
    }
  EXPECT_EQ(cases, 8 * 19);
}

TEST(CollocationKernels, WeightedHessianMatchesReference) {
  std::mt19937_64 rng(2);
  std::bernoulli_distribution zero(0.25);  // the kernel skips zero weights
  int cases = 0;
  for (int nq : {1, 2, 3, 7, 12})
    for (int m : table_sizes()) {
      const int np = m * (m + 1) / 2;
      const std::vector<double> Hp = random_values(rng, static_cast<size_t>(nq) * np);
      std::vector<double> w = random_values(rng, nq);
      for (double& x : w)
        if (zero(rng)) x = 0.0;
      std::vector<double> got(static_cast<size_t>(m) * m + 1, std::numeric_limits<double>::quiet_NaN());
      got.back() = kGuard;
      std::vector<double> want(got.size()), scale(got.size());
      std::vector<double> scratch;
      kernels::weighted_hessian(Hp.data(), w.data(), nq, m, got.data(), scratch);
      kernels::reference::weighted_hessian(Hp.data(), w.data(), nq, m, want.data());
      kernels::reference::weighted_hessian(magnitudes(Hp).data(), magnitudes(w).data(), nq, m, scale.data());
      const std::string what = describe({{"nq", nq}, {"m", m}});
      ASSERT_TRUE(all_close(got.data(), want.data(), scale.data(), static_cast<size_t>(m) * m, what));
      EXPECT_EQ(got.back(), kGuard) << what;
      for (int a = 0; a < m; ++a)
        for (int b = 0; b < a; ++b)
          ASSERT_EQ(got[a * m + b], got[b * m + a]) << what << " a=" << a << " b=" << b;
      // Only the instance for any m (m > 16) uses the caller's scratch.
      EXPECT_EQ(scratch.size(), m > 16 ? static_cast<size_t>(np) : 0u) << what;
      ++cases;
    }
  EXPECT_EQ(cases, 5 * 19);
}

TEST(CollocationKernels, WeightedHessianScratchFromALargerCallIsNotCarriedOver) {
  std::mt19937_64 rng(3);
  std::vector<double> scratch;
  for (int m : {48, 17, 23}) {  // the same scratch, shrinking then growing
    const int nq = 3, np = m * (m + 1) / 2;
    const std::vector<double> Hp = random_values(rng, static_cast<size_t>(nq) * np);
    const std::vector<double> w = random_values(rng, nq);
    std::vector<double> got(static_cast<size_t>(m) * m), want(got.size()), scale(got.size());
    kernels::weighted_hessian(Hp.data(), w.data(), nq, m, got.data(), scratch);
    kernels::reference::weighted_hessian(Hp.data(), w.data(), nq, m, want.data());
    kernels::reference::weighted_hessian(magnitudes(Hp).data(), magnitudes(w).data(), nq, m, scale.data());
    ASSERT_TRUE(all_close(got.data(), want.data(), scale.data(), got.size(), describe({{"m", m}})));
  }
}

// out = A Z for A a block of rows of a column-major matrix (lda beyond rows, as the chain's Hz),
// through the dispatch and through the general instance (table entry 0) at every depth.
TEST(CollocationKernels, RowCombinationMatchesReference) {
  std::mt19937_64 rng(4);
  int cases = 0;
  for (int depth : table_sizes())
    for (int nv : kWidths)
      for (int rows : {1, 2, 3, 4, 7})
        for (bool general : {false, true}) {
          const int lda = rows + 3;
          const std::vector<double> A = random_values(rng, static_cast<size_t>(lda) * depth);
          const std::vector<double> Z = random_values(rng, static_cast<size_t>(depth) * nv);
          const size_t n_out = static_cast<size_t>(rows) * nv;
          std::vector<double> got(n_out + 1, std::numeric_limits<double>::quiet_NaN());
          got.back() = kGuard;
          std::vector<double> want(n_out), scale(n_out);
          if (general)
            kernels::kRowCombination[0](A.data(), lda, rows, depth, Z.data(), nv, got.data());
          else
            kernels::row_combination(A.data(), lda, rows, depth, Z.data(), nv, got.data());
          kernels::reference::row_combination(A.data(), lda, rows, depth, Z.data(), nv, want.data());
          kernels::reference::row_combination(magnitudes(A).data(), lda, rows, depth, magnitudes(Z).data(),
                                              nv, scale.data());
          const std::string what =
              describe({{"depth", depth}, {"nv", nv}, {"rows", rows}, {"general instance", general}});
          ASSERT_TRUE(all_close(got.data(), want.data(), scale.data(), n_out, what));
          ASSERT_EQ(got.back(), kGuard) << what;
          ++cases;
        }
  EXPECT_EQ(cases, 19 * 14 * 5 * 2);
}

// H += X^T Y: the lower triangle as the reference's; an entry above it is either untouched or,
// where the kernel's whole vectors reach, the full product's.
TEST(CollocationKernels, AddLowerXtyMatchesReference) {
  std::mt19937_64 rng(5);
  int cases = 0;
  for (int depth : table_sizes())
    for (int n : kWidths)
      for (bool general : {false, true}) {
        const std::vector<double> X = random_values(rng, static_cast<size_t>(depth) * n);
        const std::vector<double> Y = random_values(rng, static_cast<size_t>(depth) * n);
        const size_t nn = static_cast<size_t>(n) * n;
        const std::vector<double> H0 = random_values(rng, nn);
        std::vector<double> got = H0, want = H0, scale = magnitudes(H0);
        got.push_back(kGuard);
        if (general)
          kernels::kAddLowerXty[0](X.data(), Y.data(), depth, n, got.data());
        else
          kernels::add_lower_xty(X.data(), Y.data(), depth, n, got.data());
        kernels::reference::add_lower_xty(X.data(), Y.data(), depth, n, want.data());
        kernels::reference::add_lower_xty(magnitudes(X).data(), magnitudes(Y).data(), depth, n, scale.data());
        const std::string what = describe({{"depth", depth}, {"n", n}, {"general instance", general}});
        ASSERT_EQ(got.back(), kGuard) << what;
        for (int c = 0; c < n; ++c)
          for (int a = 0; a < n; ++a) {
            const size_t i = static_cast<size_t>(c) * n + a;
            if (a >= c) {
              ASSERT_TRUE(all_close(&got[i], &want[i], &scale[i], 1,
                                    what + " a=" + std::to_string(a) + " c=" + std::to_string(c)));
            } else if (got[i] != H0[i]) {  // above the diagonal: (X^T Y)(a, c) added, or nothing
              double full = 0, full_scale = std::abs(H0[i]);
              for (int k = 0; k < depth; ++k) {
                full += X[static_cast<size_t>(k) * n + a] * Y[static_cast<size_t>(k) * n + c];
                full_scale += std::abs(X[static_cast<size_t>(k) * n + a] * Y[static_cast<size_t>(k) * n + c]);
              }
              const double expected = H0[i] + full;
              ASSERT_TRUE(all_close(
                  &got[i], &expected, &full_scale, 1,
                  what + " above the diagonal, a=" + std::to_string(a) + " c=" + std::to_string(c)));
            }
          }
        ++cases;
      }
  EXPECT_EQ(cases, 19 * 14 * 2);
}

// The tables hold an instance per count up to 16 after the general one, which the dispatch picks
// for larger counts.
TEST(CollocationKernels, DispatchTablesCoverCountsUpTo16) {
  EXPECT_EQ(kernels::kRowCombination.size(), 17u);
  EXPECT_EQ(kernels::kAddLowerXty.size(), 17u);
  EXPECT_EQ(kernels::kWeightedHessian.size(), 17u);
  EXPECT_EQ(kernels::kRowCombination[5], &kernels::row_combination<5>);
  EXPECT_EQ(kernels::kAddLowerXty[16], &kernels::add_lower_xty<16>);
  EXPECT_EQ(kernels::kWeightedHessian[0], &kernels::weighted_hessian_of<0>);
}
