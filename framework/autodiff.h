// Forward-mode automatic differentiation: first derivatives with ceres::Jet<double, N>, second
// derivatives with SecondOrderJet<N> (framework/second_order_jet.h). The nested
// Jet<Jet<double, N>, N> (Jet2 below) computes the same second derivatives at about three times
// the cost; it stays supported so that a problem's functor is checked against it in the tests.
#pragma once

#include <ceres/jet.h>

#include <type_traits>

#include "framework/second_order_jet.h"

namespace ceres {
namespace lobatto_detail {
template <class T>
struct is_jet : std::false_type {};
template <class T, int N>
struct is_jet<Jet<T, N>> : std::true_type {};
template <class T, class S>
inline constexpr bool nested_and_arithmetic = is_jet<T>::value&& std::is_arithmetic_v<S>;
// A number of another type than a plain Jet's own double (an int, a float, a long double).
template <class T, class S>
inline constexpr bool lifted_number = is_jet<T>::value || (std::is_arithmetic_v<S> && !std::is_same_v<S, T>);
}  // namespace lobatto_detail

// Ceres defines Jet<T, N> (op) T only for the Jet's own scalar T. So `2 * x` (an int) would not
// compile in a problem's dynamics, nor, for a nested Jet whose T is itself a Jet, `2.0 * x` or
// `1.0 / r`. These overloads lift the plain number into T first; ADL finds them. (Comparisons
// with any number are Ceres's own.)
#define LOBATTO_JET_NUMBER_BINARY(op)                                                                    \
  template <class T, int N, class S,                                                                     \
            std::enable_if_t<std::is_arithmetic_v<S> && lobatto_detail::lifted_number<T, S>>* = nullptr> \
  inline Jet<T, N> operator op(const Jet<T, N>& f, S s) {                                                \
    return f op T(static_cast<double>(s));                                                               \
  }                                                                                                      \
  template <class T, int N, class S,                                                                     \
            std::enable_if_t<std::is_arithmetic_v<S> && lobatto_detail::lifted_number<T, S>>* = nullptr> \
  inline Jet<T, N> operator op(S s, const Jet<T, N>& f) {                                                \
    return T(static_cast<double>(s)) op f;                                                               \
  }
LOBATTO_JET_NUMBER_BINARY(+)
LOBATTO_JET_NUMBER_BINARY(-)
LOBATTO_JET_NUMBER_BINARY(*)
LOBATTO_JET_NUMBER_BINARY(/)
#undef LOBATTO_JET_NUMBER_BINARY

#define LOBATTO_NESTED_JET_COMPOUND(op)                                               \
  template <class T, int N, class S,                                                  \
            std::enable_if_t<lobatto_detail::nested_and_arithmetic<T, S>>* = nullptr> \
  inline Jet<T, N>& operator op(Jet<T, N>& f, S s) {                                  \
    return f op T(static_cast<double>(s));                                            \
  }
LOBATTO_NESTED_JET_COMPOUND(+=)
LOBATTO_NESTED_JET_COMPOUND(-=)
LOBATTO_NESTED_JET_COMPOUND(*=)
LOBATTO_NESTED_JET_COMPOUND(/=)
#undef LOBATTO_NESTED_JET_COMPOUND
}  // namespace ceres

namespace lobatto {

template <int N>
using Jet1 = ceres::Jet<double, N>;
template <int N>
using Jet2 = ceres::Jet<ceres::Jet<double, N>, N>;

// A constant of scalar type T (double, Jet1, Jet2 or SecondOrderJet). Needed because Jet's constructor from a
// number is explicit, and a nested Jet has no constructor from double at all.
template <class T>
T constant(double c) {
  if constexpr (std::is_same_v<T, double>) {
    return c;
  } else {
    using Inner = decltype(T{}.a);
    return T(constant<Inner>(c));
  }
}

// The plain double inside any of the scalar types.
inline double value_of(double x) { return x; }
template <class T, int N>
double value_of(const ceres::Jet<T, N>& x) {
  return value_of(x.a);
}

}  // namespace lobatto
