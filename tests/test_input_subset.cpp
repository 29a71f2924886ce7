// on_input_subset: a part of a function evaluated in a derivative type as wide as its own inputs
// gives the derivatives of the same part evaluated in the full-width type, to rounding (the
// compiler fuses multiply-adds differently in loops of different lengths; a misplaced entry would
// be off by its whole size), for first
// (ceres::Jet) and second (SecondOrderJet) derivatives, and falls back to the full width when its
// arguments are not independent inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "framework/autodiff.h"
#include "framework/input_subset.h"

namespace lobatto {
namespace {

constexpr int N = 6;
using S = SecondOrderJet<N>;
using J = Jet1<N>;

// The part: three outputs of inputs 4, 1 and 3 (deliberately out of order).
template <class T>
std::array<T, 3> part(const std::array<T, 3>& w) {
  using std::cos;
  using std::exp;
  using std::sin;
  using std::sqrt;
  return {sin(w[0]) * w[1] + w[2] * w[2] * w[0], exp(w[1] * w[2]) / (1.0 + w[0] * w[0]),
          sqrt(2.0 + cos(w[2] * w[1]))};
}
// The whole function: the part's results combined with the other inputs.
template <class T>
std::array<T, 3> whole(const T* z, bool narrow) {
  const std::array<T, 3> w{z[4], z[1], z[3]};
  const auto p = narrow ? on_input_subset(w, [](const auto& v) { return part(v); }) : part(w);
  return {p[0] * z[0] + z[2], p[1] * z[5] * z[5], p[2] * z[0] * z[2]};
}

const double kAt[N] = {0.3, -0.7, 1.1, 0.45, -1.3, 0.8};

void expect_same(double narrow, double wide, const char* what, int m, int k) {
  EXPECT_NEAR(narrow, wide, 1e-14 * std::max(1.0, std::abs(wide)))
      << what << " of output " << m << ", entry " << k;
}

TEST(InputSubset, SecondDerivativesAreThoseOfTheFullWidth) {
  S z[N];
  for (int k = 0; k < N; ++k) z[k] = S::variable(kAt[k], k);
  const auto narrow = whole(z, true), wide = whole(z, false);
  for (int m = 0; m < 3; ++m) {
    expect_same(narrow[m].a, wide[m].a, "value", m, 0);
    for (int i = 0; i < N; ++i) expect_same(narrow[m].v[i], wide[m].v[i], "gradient", m, i);
    for (int k = 0; k < S::kPacked; ++k) expect_same(narrow[m].h[k], wide[m].h[k], "Hessian", m, k);
  }
  // Not vacuous: second derivatives across the subset and the rest are there.
  EXPECT_NE(wide[0].h[S::packed(4, 0)], 0.0);
  EXPECT_NE(wide[0].h[S::packed(4, 1)], 0.0);
  EXPECT_NE(wide[1].h[S::packed(5, 3)], 0.0);
}

TEST(InputSubset, FirstDerivativesAreThoseOfTheFullWidth) {
  J z[N];
  for (int k = 0; k < N; ++k) z[k] = J(kAt[k], k);
  const auto narrow = whole(z, true), wide = whole(z, false);
  for (int m = 0; m < 3; ++m) {
    expect_same(narrow[m].a, wide[m].a, "value", m, 0);
    for (int i = 0; i < N; ++i) expect_same(narrow[m].v[i], wide[m].v[i], "gradient", m, i);
  }
}

TEST(InputSubset, DoublesPassStraightThrough) {
  const auto narrow = whole(kAt, true), wide = whole(kAt, false);
  for (int m = 0; m < 3; ++m) EXPECT_EQ(narrow[m], wide[m]);
}

// Arguments that are not distinct independent inputs cannot be narrowed; the result is still right.
TEST(InputSubset, ComposedOrRepeatedArgumentsFallBackToTheFullWidth) {
  S z[N];
  for (int k = 0; k < N; ++k) z[k] = S::variable(kAt[k], k);
  const auto f = [](const auto& v) { return part(v); };
  const std::array<S, 3> composed{z[4] * z[0], z[1], z[3]};
  const std::array<S, 3> repeated{z[1], z[1], z[3]};
  for (const auto& w : {composed, repeated}) {
    const auto r = on_input_subset(w, f), ref = part(w);
    for (int m = 0; m < 3; ++m) {
      EXPECT_EQ(r[m].a, ref[m].a);
      for (int i = 0; i < N; ++i) EXPECT_EQ(r[m].v[i], ref[m].v[i]);
      for (int k = 0; k < S::kPacked; ++k) EXPECT_EQ(r[m].h[k], ref[m].h[k]);
    }
  }
  // The repeated input's second derivative is the full one, d2/dz1^2 of part(z1, z1, z3).
  const auto r = on_input_subset(repeated, f);
  const double h = 1e-4;
  auto p0 = [&](double z1) { return part(std::array<double, 3>{z1, z1, kAt[3]})[0]; };
  const double fd = (p0(kAt[1] + h) - 2 * p0(kAt[1]) + p0(kAt[1] - h)) / (h * h);
  EXPECT_NEAR(r[0].h[S::packed(1, 1)], fd, 1e-6);
}

// y = c(wa) + M(wa) g(wb): two outputs, g of size 2.
template <class T>
std::array<T, 6> affine_a(const std::array<T, 2>& w) {  // c (2), then M (2 x 2, row-major)
  using std::cos;
  using std::sin;
  return {sin(w[0]) * w[1], w[0] * w[0], cos(w[1]), w[0] * w[1], w[1] * w[1] + 1.0, sin(w[0] + w[1])};
}
template <class T>
std::array<T, 2> affine_g(const std::array<T, 2>& w) {
  using std::cos;
  using std::exp;
  return {exp(w[0]) * w[1], cos(w[0] * w[1])};
}
template <class T>
std::array<T, 2> affine_whole(const T* z, bool narrow, int second_b = 0) {
  const std::array<T, 2> wa{z[4], z[1]}, wb{z[3], z[second_b]};
  const auto fa = [](const auto& w) { return affine_a(w); };
  const auto fb = [](const auto& w) { return affine_g(w); };
  if (narrow) return affine_on_input_subsets(wa, fa, wb, fb);
  const auto a = affine_a(wa);
  const auto g = affine_g(wb);
  return {a[0] + a[2] * g[0] + a[3] * g[1], a[1] + a[4] * g[0] + a[5] * g[1]};
}

TEST(InputSubset, AffineCombinationHasTheFullWidthDerivatives) {
  S z[N];
  J zj[N];
  for (int k = 0; k < N; ++k) z[k] = S::variable(kAt[k], k), zj[k] = J(kAt[k], k);
  // second_b = 0: disjoint subsets, narrowed; second_b = 1: input 1 in both, the full-width path.
  for (int second_b : {0, 1}) {
    const auto narrow = affine_whole(z, true, second_b), wide = affine_whole(z, false, second_b);
    const auto narrow_j = affine_whole(zj, true, second_b), wide_j = affine_whole(zj, false, second_b);
    for (int m = 0; m < 2; ++m) {
      expect_same(narrow[m].a, wide[m].a, "value", m, 0);
      for (int i = 0; i < N; ++i) expect_same(narrow[m].v[i], wide[m].v[i], "gradient", m, i);
      for (int k = 0; k < S::kPacked; ++k) expect_same(narrow[m].h[k], wide[m].h[k], "Hessian", m, k);
      for (int i = 0; i < N; ++i) expect_same(narrow_j[m].v[i], wide_j[m].v[i], "first-order gradient", m, i);
    }
    // Not vacuous: the cross second derivatives (across the two subsets) are there.
    EXPECT_NE(wide[0].h[S::packed(4, 3)], 0.0);
    EXPECT_NE(wide[1].h[S::packed(3, 1)], 0.0);
  }
  const double d[N] = {kAt[0], kAt[1], kAt[2], kAt[3], kAt[4], kAt[5]};
  EXPECT_EQ(affine_whole(d, true)[0], affine_whole(d, false)[0]);
}

// By address: the same results as by value (to rounding, as above), narrowed or not, inside a
// scope of known seeds or not.
template <class T>
std::array<T, 3> whole_by_address(const T* z) {
  const auto p = on_input_subset(input_refs(z[4], z[1], z[3]), [](const auto& v) { return part(v); });
  return {p[0] * z[0] + z[2], p[1] * z[5] * z[5], p[2] * z[0] * z[2]};
}
template <class T>
std::array<T, 2> affine_by_address(const T* z, int second_b = 0) {
  std::array<T, 2> y;
  affine_on_input_subsets(
      input_refs(z[4], z[1]), [](const auto& w) { return affine_a(w); }, input_refs(z[3], z[second_b]),
      [](const auto& w) { return affine_g(w); }, y.data());
  return y;
}

TEST(InputSubset, ByAddressGivesTheSameAsByValue) {
  S z[N];
  for (int k = 0; k < N; ++k) z[k] = S::variable(kAt[k], k);
  auto check = [&](const char* where) {
    const auto a = whole_by_address(z), b = whole(z, true);
    for (int m = 0; m < 3; ++m) {
      SCOPED_TRACE(where);
      expect_same(a[m].a, b[m].a, "value", m, 0);
      for (int i = 0; i < N; ++i) expect_same(a[m].v[i], b[m].v[i], "gradient", m, i);
      for (int k = 0; k < S::kPacked; ++k) expect_same(a[m].h[k], b[m].h[k], "Hessian", m, k);
    }
    for (int second_b : {0, 1}) {
      const auto c = affine_by_address(z, second_b), d = affine_whole(z, true, second_b);
      for (int m = 0; m < 2; ++m) {
        SCOPED_TRACE(where);
        expect_same(c[m].a, d[m].a, "value", m, 0);
        for (int i = 0; i < N; ++i) expect_same(c[m].v[i], d[m].v[i], "gradient", m, i);
        for (int k = 0; k < S::kPacked; ++k) expect_same(c[m].h[k], d[m].h[k], "Hessian", m, k);
      }
    }
  };
  check("seeds found by their numbers");
  {
    const detail::SeedScope<N> scope(z, N);
    check("seeds known by address");
  }
  const double d[N] = {kAt[0], kAt[1], kAt[2], kAt[3], kAt[4], kAt[5]};
  expect_same(whole_by_address(d)[1], whole(d, false)[1], "value", 1, 0);
  expect_same(affine_by_address(d)[0], affine_whole(d, false)[0], "value", 0, 0);
  J zj[N];
  for (int k = 0; k < N; ++k) zj[k] = J(kAt[k], k);
  expect_same(whole_by_address(zj)[2].v[3], whole(zj, false)[2].v[3], "first-order gradient", 2, 3);
}

// The narrow type is the one evaluated, by address as by value, for either derivative type (a
// by-address form that lost the narrowing would still give the right numbers, only slowly).
template <class T>
struct Width {
  static constexpr int value = 0;
};
template <int K>
struct Width<SecondOrderJet<K>> {
  static constexpr int value = K;
};
template <int K>
struct Width<ceres::Jet<double, K>> {
  static constexpr int value = K;
};
TEST(InputSubset, ByAddressEvaluatesInTheNarrowType) {
  S z[N];
  J zj[N];
  for (int k = 0; k < N; ++k) z[k] = S::variable(kAt[k], k), zj[k] = J(kAt[k], k);
  int seen = -1;
  const auto f = [&](const auto& v) {
    seen = Width<std::decay_t<decltype(v[0])>>::value;
    return part(v);
  };
  on_input_subset(input_refs(z[4], z[1], z[3]), f);
  EXPECT_EQ(seen, 3);
  on_input_subset(input_refs(zj[4], zj[1], zj[3]), f);
  EXPECT_EQ(seen, 3);
  int seen_a = -1, seen_b = -1;
  const auto fa = [&](const auto& w) {
    seen_a = Width<std::decay_t<decltype(w[0])>>::value;
    return affine_a(w);
  };
  const auto fb = [&](const auto& w) {
    seen_b = Width<std::decay_t<decltype(w[0])>>::value;
    return affine_g(w);
  };
  S y[2];
  affine_on_input_subsets(input_refs(z[4], z[1]), fa, input_refs(z[3], z[0]), fb, y);
  EXPECT_EQ(seen_a, 2);
  EXPECT_EQ(seen_b, 2);
  J yj[2];
  seen_a = seen_b = -1;
  affine_on_input_subsets(input_refs(zj[4], zj[1]), fa, input_refs(zj[3], zj[0]), fb, yj);
  EXPECT_EQ(seen_a, 2);
  EXPECT_EQ(seen_b, 2);
}

// Known seeds are recognised by address only at their own addresses; scopes nest.
TEST(InputSubset, KnownSeedsAreTheirAddressesOnly) {
  S z[N], other[N];
  for (int k = 0; k < N; ++k) z[k] = S::variable(kAt[k], k), other[k] = z[k];
  EXPECT_EQ(detail::known_seed_index(&z[2]), -1);  // no scope
  {
    const detail::SeedScope<N> outer(z, N);
    EXPECT_EQ(detail::known_seed_index(&z[0]), 0);
    EXPECT_EQ(detail::known_seed_index(&z[5]), 5);
    EXPECT_EQ(detail::known_seed_index(&other[3]), -1);  // a copy: found by its numbers instead
    {
      const detail::SeedScope<N> inner(other + 1, 2);
      EXPECT_EQ(detail::known_seed_index(&other[2]), 1);
      EXPECT_EQ(detail::known_seed_index(&other[3]), -1);
      EXPECT_EQ(detail::known_seed_index(&z[0]), -1);
    }
    EXPECT_EQ(detail::known_seed_index(&z[4]), 4);
    // A composed argument passed by address is not a seed: the full-width result.
    const S composed = z[4] * z[0];
    const auto f = [](const auto& v) { return part(v); };
    const auto r = on_input_subset(input_refs(composed, z[1], z[3]), f);
    const auto ref = part(std::array<S, 3>{composed, z[1], z[3]});
    for (int m = 0; m < 3; ++m)
      for (int k = 0; k < S::kPacked; ++k) EXPECT_EQ(r[m].h[k], ref[m].h[k]);
  }
  EXPECT_EQ(detail::known_seed_index(&z[0]), -1);
}

}  // namespace
}  // namespace lobatto
