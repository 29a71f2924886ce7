// Part of a point function that depends on only K of its N inputs, differentiated in a
// derivative type K wide instead of N wide.
//
// Forward-mode derivatives cost in proportion to their width: a SecondOrderJet<N> carries
// 1 + N + N (N + 1) / 2 numbers (66 for ten inputs, 36 for seven), a ceres::Jet<double, N>
// carries N + 1. When the expensive part of a function (the lunar dynamics' orbit geometry,
// Kepler solve and third-body terms) depends on a subset of the inputs only, evaluating it in the
// narrow type and widening its results afterwards gives the same derivatives for less work.
//
//   const std::array<T, 3> w{z[0], z[2], z[5]};
//   const auto r = on_input_subset(w, [&](const auto& w) {  // w: std::array<S, 3>
//     using S = std::decay_t<decltype(w[0])>;
//     return std::array<S, 2>{sin(w[0]) * w[1], w[2] * w[2]};
//   });
//
// The callable must accept std::array<S, K> for S = T and S = the narrow type and return
// std::array<S, M>. Narrowing applies when every w[k] is an independent input (a seed: gradient
// a unit vector, no second derivative) of a distinct index, as they are where the framework
// evaluates a point function; anything else (a composed argument, the same input twice, a
// nested Jet) is evaluated in T as it is, so the result is right in every case.
#pragma once

#include <ceres/jet.h>

#include <array>
#include <cstddef>
#include <type_traits>

#include "framework/second_order_jet.h"

namespace lobatto {

// Any scalar type: nothing to narrow.
template <class T, std::size_t K, class F>
auto on_input_subset(const std::array<T, K>& w, F&& f) {
  return f(w);
}

namespace detail {
// Index of the input that x is the seed of, or -1.
template <int N>
int seed_index(const SecondOrderJet<N>& x) {
  for (double h : x.h)
    if (h != 0.0) return -1;
  int k = -1;
  for (int i = 0; i < N; ++i) {
    if (x.v[i] == 0.0) continue;
    if (x.v[i] != 1.0 || k >= 0) return -1;
    k = i;
  }
  return k;
}
template <int N>
int seed_index(const ceres::Jet<double, N>& x) {
  int k = -1;
  for (int i = 0; i < N; ++i) {
    if (x.v[i] == 0.0) continue;
    if (x.v[i] != 1.0 || k >= 0) return -1;
    k = i;
  }
  return k;
}
// Fills idx with the seeds' input indices; false unless all are seeds of distinct inputs.
template <class T, std::size_t K>
bool seed_indices(const std::array<T, K>& w, int (&idx)[K]) {
  for (std::size_t k = 0; k < K; ++k) {
    idx[k] = seed_index(w[k]);
    if (idx[k] < 0) return false;
    for (std::size_t l = 0; l < k; ++l)
      if (idx[l] == idx[k]) return false;
  }
  return true;
}
}  // namespace detail

template <int N, std::size_t K, class F>
auto on_input_subset(const std::array<SecondOrderJet<N>, K>& w, F&& f) {
  using Wide = SecondOrderJet<N>;
  using Narrow = SecondOrderJet<static_cast<int>(K)>;
  using Result = decltype(f(w));
  int idx[K];
  if (!detail::seed_indices(w, idx)) return f(w);
  std::array<Narrow, K> n;
  for (std::size_t k = 0; k < K; ++k) n[k] = Narrow::variable(w[k].a, static_cast<int>(k));
  const auto r = f(n);
  static_assert(std::tuple_size_v<std::decay_t<decltype(r)>> == std::tuple_size_v<Result>,
                "the callable returns as many values for either scalar type");
  // Where each narrow second derivative goes in the wide packed triangle.
  int to_wide[Narrow::kPacked];
  for (std::size_t k = 0; k < K; ++k)
    for (std::size_t l = 0; l <= k; ++l) {
      const int i = idx[k], j = idx[l];
      to_wide[Narrow::packed(k, l)] = i >= j ? Wide::packed(i, j) : Wide::packed(j, i);
    }
  Result out;  // zero-filled by the default constructor
  for (std::size_t m = 0; m < r.size(); ++m) {
    Wide& o = out[m];
    o.a = r[m].a;
    for (std::size_t k = 0; k < K; ++k) o.v[idx[k]] = r[m].v[k];
    for (int p = 0; p < Narrow::kPacked; ++p) o.h[to_wide[p]] = r[m].h[p];
  }
  return out;
}

template <int N, std::size_t K, class F>
auto on_input_subset(const std::array<ceres::Jet<double, N>, K>& w, F&& f) {
  using Narrow = ceres::Jet<double, static_cast<int>(K)>;
  using Result = decltype(f(w));
  int idx[K];
  if (!detail::seed_indices(w, idx)) return f(w);
  std::array<Narrow, K> n;
  for (std::size_t k = 0; k < K; ++k) n[k] = Narrow(w[k].a, static_cast<int>(k));
  const auto r = f(n);
  static_assert(std::tuple_size_v<std::decay_t<decltype(r)>> == std::tuple_size_v<Result>,
                "the callable returns as many values for either scalar type");
  Result out;
  for (std::size_t m = 0; m < r.size(); ++m) {
    out[m].a = r[m].a;
    out[m].v.setZero();
    for (std::size_t k = 0; k < K; ++k) out[m].v[idx[k]] = r[m].v[k];
  }
  return out;
}

}  // namespace lobatto
