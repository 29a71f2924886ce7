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
// std::array<S, M>, computed from w alone: anything it captures is a constant to it (capturing
// the value of another input would drop that input's derivatives). Narrowing applies when every w[k] is an
// independent input (a seed: gradient a unit vector, no second derivative) of a distinct index, as they are
// where the framework evaluates a point function; anything else (a composed argument, the same input twice, a
// nested Jet) is evaluated in T as it is, so the result is right in every case.
//
// affine_on_input_subsets(wa, fa, wb, fb) is the common case of dynamics affine in a vector of
// functions of other inputs (a thrust acceleration of the controls and the mass, say):
// y = c(wa) + M(wa) g(wb), each part differentiated on its own subset, the product rule across
// them done once per output instead of in full-width arithmetic for every product.
//
// Both also take their arguments by address, input_refs(z[4], z[2], ...), and affine_on_input_subsets
// can write its outputs in place (a last argument T* out): a ten-input SecondOrderJet is 66 numbers.
// An argument that is the very input jet the framework passed in (AutoDiffFunction's, or a narrowed
// evaluation's own) is then recognised as a seed by its address, without reading its numbers. (The
// copies and the scans were a tenth of the lunar Jacobian pass.)
#pragma once

#include <ceres/jet.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <type_traits>
#include <utility>

#include "framework/second_order_jet.h"

namespace lobatto {

// Any scalar type: nothing to narrow.
template <class T, std::size_t K, class F>
auto on_input_subset(const std::array<T, K>& w, F&& f) {
  return f(w);
}

// The addresses of a function's arguments, for the by-address forms below.
template <class T, class... R>
std::array<const T*, 1 + sizeof...(R)> input_refs(const T& first, const R&... rest) {
  static_assert((std::is_same_v<T, R> && ...), "arguments of one scalar type");
  return {&first, &rest...};
}

namespace detail {
template <class T, std::size_t K>
std::array<T, K> values(const std::array<const T*, K>& w) {
  std::array<T, K> v;
  for (std::size_t k = 0; k < K; ++k) v[k] = *w[k];
  return v;
}
template <class T, std::size_t K>
std::array<const T*, K> addresses(const std::array<T, K>& w) {
  std::array<const T*, K> p;
  for (std::size_t k = 0; k < K; ++k) p[k] = &w[k];
  return p;
}

// The seeds of the innermost evaluation on this thread that made them (count inputs of width N,
// consecutive from begin): a jet at one of those addresses is that input, without looking at it.
template <int N>
struct KnownSeeds {
  static inline thread_local const SecondOrderJet<N>* begin = nullptr;
  static inline thread_local int count = 0;
};
// Declares seeds[0, count) for the scope's lifetime, then restores the enclosing scope's.
template <int N>
class SeedScope {
 public:
  SeedScope(const SecondOrderJet<N>* seeds, int count)
      : begin_(KnownSeeds<N>::begin), count_(KnownSeeds<N>::count) {
    KnownSeeds<N>::begin = seeds;
    KnownSeeds<N>::count = count;
  }
  ~SeedScope() {
    KnownSeeds<N>::begin = begin_;
    KnownSeeds<N>::count = count_;
  }
  SeedScope(const SeedScope&) = delete;
  SeedScope& operator=(const SeedScope&) = delete;

 private:
  const SecondOrderJet<N>* begin_;
  int count_;
};
template <int N>
int known_seed_index(const SecondOrderJet<N>* x) {
  const SecondOrderJet<N>* b = KnownSeeds<N>::begin;
  // std::less: a total order on pointers, also into different arrays.
  const std::less<const SecondOrderJet<N>*> before;
  if (b == nullptr || before(x, b) || !before(x, b + KnownSeeds<N>::count)) return -1;
  return static_cast<int>(x - b);
}
}  // namespace detail

namespace detail {
// R, the number of outputs, from fa's R (1 + C) and fb's C values.
template <class A, class G>
constexpr std::size_t affine_rows() {
  constexpr std::size_t na = std::tuple_size_v<A>, c = std::tuple_size_v<G>;
  static_assert(na % (c + 1) == 0,
                "fa returns c (R values), then M (R x C, row-major); fb returns g (C values)");
  return na / (c + 1);
}
template <class T, class A, class G>
auto affine_combine(const A& a, const G& g) {
  constexpr std::size_t R = affine_rows<A, G>(), C = std::tuple_size_v<G>;
  std::array<T, R> y;
  for (std::size_t i = 0; i < R; ++i) {
    y[i] = a[i];
    for (std::size_t k = 0; k < C; ++k) y[i] += a[R + i * C + k] * g[k];
  }
  return y;
}
}  // namespace detail

// y = c(wa) + M(wa) g(wb) for any scalar type, in that type.
template <class T, std::size_t KA, std::size_t KB, class FA, class FB>
auto affine_on_input_subsets(const std::array<T, KA>& wa, FA&& fa, const std::array<T, KB>& wb, FB&& fb) {
  return detail::affine_combine<T>(fa(wa), fb(wb));
}

namespace detail {
// Index of the input that x is the seed of, or -1. (Branch-free scans: this runs for every
// argument of every narrowed evaluation; the curvature test ORs the bits below the sign, so that
// -0.0 counts as zero and a NaN does not.)
template <int N>
int seed_index(const double* v, const double* h, int nh) {
  std::uint64_t bits = 0;
  for (int k = 0; k < nh; ++k) bits |= std::bit_cast<std::uint64_t>(h[k]) & 0x7fffffffffffffffULL;
  int nonzero = 0, index = -1;
  bool unit = true;
  for (int i = 0; i < N; ++i) {
    const bool nz = v[i] != 0.0;
    nonzero += nz;
    unit &= !nz || v[i] == 1.0;
    index = nz ? i : index;
  }
  return bits == 0 && unit && nonzero == 1 ? index : -1;
}
template <int N>
int seed_index(const SecondOrderJet<N>& x) {
  return seed_index<N>(x.v, x.h, SecondOrderJet<N>::kPacked);
}
template <int N>
int seed_index(const ceres::Jet<double, N>& x) {
  return seed_index<N>(x.v.data(), nullptr, 0);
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
// The same for arguments by address: a known seed by its address, anything else by its numbers.
template <int N, std::size_t K>
bool seed_indices(const std::array<const SecondOrderJet<N>*, K>& w, int (&idx)[K]) {
  for (std::size_t k = 0; k < K; ++k) {
    idx[k] = known_seed_index(w[k]);
    if (idx[k] < 0) idx[k] = seed_index(*w[k]);
    if (idx[k] < 0) return false;
    for (std::size_t l = 0; l < k; ++l)
      if (idx[l] == idx[k]) return false;
  }
  return true;
}
// Both subsets independent inputs, and no input in both.
template <class T, std::size_t KA, std::size_t KB>
bool disjoint_seed_indices(const std::array<T, KA>& wa, int (&ia)[KA], const std::array<T, KB>& wb,
                           int (&ib)[KB]) {
  if (!seed_indices(wa, ia) || !seed_indices(wb, ib)) return false;
  for (int i : ia)
    for (int j : ib)
      if (i == j) return false;
  return true;
}
template <int N>
constexpr int wide_packed(int i, int j) {
  return i >= j ? SecondOrderJet<N>::packed(i, j) : SecondOrderJet<N>::packed(j, i);
}
// Where each second derivative of a K-input jet on inputs idx goes in an N-input jet's triangle.
template <int N, std::size_t K>
void packed_map(const int (&idx)[K], int* to_wide) {
  for (std::size_t k = 0; k < K; ++k)
    for (std::size_t l = 0; l <= k; ++l)
      to_wide[SecondOrderJet<static_cast<int>(K)>::packed(k, l)] = wide_packed<N>(idx[k], idx[l]);
}
// o's gradient and second derivatives on the inputs idx from the narrow r (o's others untouched).
template <int N, std::size_t K>
void scatter(const SecondOrderJet<static_cast<int>(K)>& r, const int (&idx)[K], const int* to_wide,
             SecondOrderJet<N>& o) {
  for (std::size_t k = 0; k < K; ++k) o.v[idx[k]] = r.v[k];
  for (int p = 0; p < SecondOrderJet<static_cast<int>(K)>::kPacked; ++p) o.h[to_wide[p]] = r.h[p];
}
// Row i of y = c + M g on each subset: on wa, c_i + M_i g with g's value; on wb, M_i's value
// times g. (The second derivatives across the subsets, grad M_ik grad g_k^T, are the caller's.)
template <std::size_t R, std::size_t C, class A, class G>
auto affine_row_on_each_subset(const A& a, const G& g, std::size_t i) {
  auto ya = a[i];
  std::decay_t<decltype(g[0])> yb(0.0);
  for (std::size_t k = 0; k < C; ++k) {
    ya += a[R + i * C + k] * g[k].a;
    yb += g[k] * a[R + i * C + k].a;
  }
  return std::pair{ya, yb};
}
}  // namespace detail

namespace detail {
// on_input_subset for SecondOrderJet arguments by address; fallback() when they are not seeds.
template <int N, std::size_t K, class F, class Fallback>
auto narrowed(const std::array<const SecondOrderJet<N>*, K>& w, F& f, Fallback&& fallback) {
  using Narrow = SecondOrderJet<static_cast<int>(K)>;
  using Result = decltype(fallback());
  int idx[K];
  if (!seed_indices(w, idx)) return fallback();
  std::array<Narrow, K> n;
  for (std::size_t k = 0; k < K; ++k) n[k] = Narrow::variable(w[k]->a, static_cast<int>(k));
  const SeedScope<static_cast<int>(K)> scope(n.data(), static_cast<int>(K));
  const auto r = f(n);
  static_assert(std::tuple_size_v<std::decay_t<decltype(r)>> == std::tuple_size_v<Result>,
                "the callable returns as many values for either scalar type");
  int to_wide[Narrow::kPacked];
  packed_map<N>(idx, to_wide);
  Result out;  // zero-filled by the default constructor
  for (std::size_t m = 0; m < r.size(); ++m) {
    out[m].a = r[m].a;
    scatter(r[m], idx, to_wide, out[m]);
  }
  return out;
}
}  // namespace detail

template <int N, std::size_t K, class F>
auto on_input_subset(const std::array<SecondOrderJet<N>, K>& w, F&& f) {
  return detail::narrowed(detail::addresses(w), f, [&] { return f(w); });
}
template <int N, std::size_t K, class F>
auto on_input_subset(const std::array<const SecondOrderJet<N>*, K>& w, F&& f) {
  return detail::narrowed(w, f, [&] { return f(detail::values(w)); });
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

namespace detail {
// y = c(wa) + M(wa) g(wb) for SecondOrderJet arguments by address, written to y[0, R).
template <int N, std::size_t KA, std::size_t KB, class FA, class FB>
void affine_into(const std::array<const SecondOrderJet<N>*, KA>& wa, FA& fa,
                 const std::array<const SecondOrderJet<N>*, KB>& wb, FB& fb, SecondOrderJet<N>* y) {
  using Wide = SecondOrderJet<N>;
  using NA = SecondOrderJet<static_cast<int>(KA)>;
  using NB = SecondOrderJet<static_cast<int>(KB)>;
  int ia[KA], ib[KB];
  if (!disjoint_seed_indices(wa, ia, wb, ib)) {
    const auto r = affine_combine<Wide>(fa(values(wa)), fb(values(wb)));
    std::copy(r.begin(), r.end(), y);
    return;
  }
  std::array<NA, KA> na;
  std::array<NB, KB> nb;
  for (std::size_t k = 0; k < KA; ++k) na[k] = NA::variable(wa[k]->a, static_cast<int>(k));
  for (std::size_t k = 0; k < KB; ++k) nb[k] = NB::variable(wb[k]->a, static_cast<int>(k));
  const auto a = [&] {
    const SeedScope<static_cast<int>(KA)> scope(na.data(), static_cast<int>(KA));
    return fa(na);
  }();
  const auto g = [&] {
    const SeedScope<static_cast<int>(KB)> scope(nb.data(), static_cast<int>(KB));
    return fb(nb);
  }();
  constexpr std::size_t R = affine_rows<std::decay_t<decltype(a)>, std::decay_t<decltype(g)>>();
  constexpr std::size_t C = std::tuple_size_v<std::decay_t<decltype(g)>>;
  int aa[NA::kPacked], bb[NB::kPacked], ab[KA * KB];
  packed_map<N>(ia, aa);
  packed_map<N>(ib, bb);
  for (std::size_t p = 0; p < KA; ++p)
    for (std::size_t q = 0; q < KB; ++q) ab[p * KB + q] = wide_packed<N>(ia[p], ib[q]);
  for (std::size_t i = 0; i < R; ++i) {
    const auto [ya, yb] = affine_row_on_each_subset<R, C>(a, g, i);
    Wide& o = y[i];
    // Every entry is written below when the subsets cover all N inputs; otherwise the rest are 0.
    if (KA + KB < static_cast<std::size_t>(N)) std::memset(static_cast<void*>(&o), 0, sizeof(Wide));
    o.a = ya.a;
    scatter(ya, ia, aa, o);
    scatter(yb, ib, bb, o);
    for (std::size_t p = 0; p < KA; ++p)
      for (std::size_t q = 0; q < KB; ++q) {
        double cross = 0.0;
        for (std::size_t k = 0; k < C; ++k) cross += a[R + i * C + k].v[p] * g[k].v[q];
        o.h[ab[p * KB + q]] = cross;
      }
  }
}
template <class FA, class FB, class S, std::size_t KA, std::size_t KB>
constexpr std::size_t affine_outputs() {
  using A = std::invoke_result_t<FA&, const std::array<S, KA>&>;
  using G = std::invoke_result_t<FB&, const std::array<S, KB>&>;
  return affine_rows<A, G>();
}
}  // namespace detail

template <int N, std::size_t KA, std::size_t KB, class FA, class FB>
auto affine_on_input_subsets(const std::array<SecondOrderJet<N>, KA>& wa, FA&& fa,
                             const std::array<SecondOrderJet<N>, KB>& wb, FB&& fb) {
  constexpr std::size_t R = detail::affine_outputs<FA, FB, SecondOrderJet<N>, KA, KB>();
  std::array<SecondOrderJet<N>, R> y;
  detail::affine_into(detail::addresses(wa), fa, detail::addresses(wb), fb, y.data());
  return y;
}
template <int N, std::size_t KA, std::size_t KB, class FA, class FB>
auto affine_on_input_subsets(const std::array<const SecondOrderJet<N>*, KA>& wa, FA&& fa,
                             const std::array<const SecondOrderJet<N>*, KB>& wb, FB&& fb) {
  constexpr std::size_t R = detail::affine_outputs<FA, FB, SecondOrderJet<N>, KA, KB>();
  std::array<SecondOrderJet<N>, R> y;
  detail::affine_into(wa, fa, wb, fb, y.data());
  return y;
}
template <int N, std::size_t KA, std::size_t KB, class FA, class FB>
void affine_on_input_subsets(const std::array<const SecondOrderJet<N>*, KA>& wa, FA&& fa,
                             const std::array<const SecondOrderJet<N>*, KB>& wb, FB&& fb,
                             SecondOrderJet<N>* out) {
  detail::affine_into(wa, fa, wb, fb, out);
}

template <int N, std::size_t KA, std::size_t KB, class FA, class FB>
auto affine_on_input_subsets(const std::array<ceres::Jet<double, N>, KA>& wa, FA&& fa,
                             const std::array<ceres::Jet<double, N>, KB>& wb, FB&& fb) {
  using Wide = ceres::Jet<double, N>;
  using NA = ceres::Jet<double, static_cast<int>(KA)>;
  using NB = ceres::Jet<double, static_cast<int>(KB)>;
  int ia[KA], ib[KB];
  if (!detail::disjoint_seed_indices(wa, ia, wb, ib)) return detail::affine_combine<Wide>(fa(wa), fb(wb));
  std::array<NA, KA> na;
  std::array<NB, KB> nb;
  for (std::size_t k = 0; k < KA; ++k) na[k] = NA(wa[k].a, static_cast<int>(k));
  for (std::size_t k = 0; k < KB; ++k) nb[k] = NB(wb[k].a, static_cast<int>(k));
  const auto a = fa(na);
  const auto g = fb(nb);
  constexpr std::size_t R = detail::affine_rows<std::decay_t<decltype(a)>, std::decay_t<decltype(g)>>();
  constexpr std::size_t C = std::tuple_size_v<std::decay_t<decltype(g)>>;
  std::array<Wide, R> y;
  for (std::size_t i = 0; i < R; ++i) {
    const auto [ya, yb] = detail::affine_row_on_each_subset<R, C>(a, g, i);
    y[i].a = ya.a;
    y[i].v.setZero();
    for (std::size_t p = 0; p < KA; ++p) y[i].v[ia[p]] = ya.v[p];
    for (std::size_t p = 0; p < KB; ++p) y[i].v[ib[p]] = yb.v[p];
  }
  return y;
}

// By address for any other scalar type (double, ceres::Jet): the values, by the forms above.
// (Defined after all of them: a call from a template finds overloads in namespace lobatto by
// argument-dependent lookup only for lobatto's own types, so the ceres::Jet forms must be visible
// here, or Jets would silently take the unnarrowed path.)
template <class T, std::size_t K, class F>
auto on_input_subset(const std::array<const T*, K>& w, F&& f) {
  return on_input_subset(detail::values(w), std::forward<F>(f));
}
template <class T, std::size_t KA, std::size_t KB, class FA, class FB>
auto affine_on_input_subsets(const std::array<const T*, KA>& wa, FA&& fa, const std::array<const T*, KB>& wb,
                             FB&& fb) {
  return affine_on_input_subsets(detail::values(wa), std::forward<FA>(fa), detail::values(wb),
                                 std::forward<FB>(fb));
}
// The same, written to out[0, R) (R outputs).
template <class T, std::size_t KA, std::size_t KB, class FA, class FB>
void affine_on_input_subsets(const std::array<const T*, KA>& wa, FA&& fa, const std::array<const T*, KB>& wb,
                             FB&& fb, T* out) {
  const auto y = affine_on_input_subsets(wa, std::forward<FA>(fa), wb, std::forward<FB>(fb));
  for (std::size_t i = 0; i < y.size(); ++i) out[i] = y[i];
}

}  // namespace lobatto
