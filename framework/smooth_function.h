// A vector function R^n -> R^m with exact first and second derivatives, built from a functor
// templated on its scalar type (the way ceres::AutoDiffCostFunction wraps a cost functor).
#pragma once

#include <algorithm>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "framework/autodiff.h"
#include "framework/input_subset.h"
#include "framework/second_order_jet.h"

namespace lobatto {

class SmoothFunction {
 public:
  SmoothFunction(int inputs, int outputs) : inputs_(inputs), outputs_(outputs) {}
  virtual ~SmoothFunction() = default;
  int inputs() const { return inputs_; }
  int outputs() const { return outputs_; }

  virtual void value(const double* z, double* out) const = 0;
  // J is row-major, outputs x inputs.
  virtual void jacobian(const double* z, double* out, double* J) const = 0;
  // Every output's Hessian: H[k * n * n + a * n + b] = d2 out_k / dz_a dz_b; plus out and J.
  virtual void hessians(const double* z, double* out, double* J, double* H) const = 0;
  // The same, each Hessian's lower triangle packed by rows: Hp[k * packed_size() + packed(a, b)]
  // for b <= a, half the numbers to store and read (what the transcriptions use).
  static int packed(int a, int b) { return a * (a + 1) / 2 + b; }
  int packed_size() const { return inputs_ * (inputs_ + 1) / 2; }
  virtual void hessians_packed(const double* z, double* out, double* J, double* Hp) const {
    const int n = inputs_, m = outputs_;
    std::vector<double> H(static_cast<size_t>(m) * n * n);
    hessians(z, out, J, H.data());
    for (int k = 0; k < m; ++k)
      for (int a = 0; a < n; ++a)
        for (int b = 0; b <= a; ++b) Hp[k * packed_size() + packed(a, b)] = H[(k * n + a) * n + b];
  }

 private:
  int inputs_;
  int outputs_;
};

using SmoothFunctionPtr = std::shared_ptr<const SmoothFunction>;

namespace detail {
// Jet widths compiled for every functor; the smallest that holds the inputs is used.
template <class Visitor>
void with_width(int n, Visitor&& visit) {
  if (n <= 6) {
    visit.template operator()<6>();
  } else if (n <= 10) {  // 7 states + 2 controls + time: the lunar problem
    visit.template operator()<10>();
  } else if (n <= 12) {
    visit.template operator()<12>();
  } else if (n <= 24) {
    visit.template operator()<24>();
  } else if (n <= 48) {
    visit.template operator()<48>();
  } else {
    throw std::invalid_argument("a function of " + std::to_string(n) +
                                " inputs is wider than the 48 that automatic differentiation "
                                "is compiled for");
  }
}
}  // namespace detail

// F: callable as f(const T* z, T* out) for T = double, Jet1<N> (first derivatives) and
// SecondOrderJet<N> (second derivatives).
template <class F>
class AutoDiffFunction final : public SmoothFunction {
 public:
  AutoDiffFunction(F f, int inputs, int outputs) : SmoothFunction(inputs, outputs), f_(std::move(f)) {
    if (inputs > 48) detail::with_width(inputs, []<int N>() {});
  }

  void value(const double* z, double* out) const override { f_(z, out); }

  void jacobian(const double* z, double* out, double* J) const override {
    const int n = inputs(), m = outputs();
    detail::with_width(n, [&]<int N>() {
      // Reused per thread: these run once per collocation point and NLP evaluation.
      // Seeded once per thread, as in second_order below.
      thread_local std::vector<Jet1<N>> zj = [] {
        std::vector<Jet1<N>> seeds(N);
        for (int a = 0; a < N; ++a) seeds[a] = Jet1<N>(0.0, a);
        return seeds;
      }();
      thread_local std::vector<Jet1<N>> oj;
      oj.resize(m);
      for (int a = 0; a < n; ++a) zj[a].a = z[a];
      for (auto& o : oj) o = Jet1<N>(0.0);
      f_(zj.data(), oj.data());
      for (int k = 0; k < m; ++k) {
        out[k] = oj[k].a;
        for (int a = 0; a < n; ++a) J[k * n + a] = oj[k].v[a];
      }
    });
  }

  void hessians_packed(const double* z, double* out, double* J, double* Hp) const override {
    const int n = inputs(), np = packed_size();
    second_order(z, [&](int k, const auto& o) {
      out[k] = o.a;
      for (int a = 0; a < n; ++a) J[k * n + a] = o.v[a];
      // The packed triangle of a jet wider than n inputs starts the same way: its first np entries.
      constexpr int kAll = std::decay_t<decltype(o)>::kPacked;
      if (np == kAll)
        std::copy(o.h, o.h + kAll, Hp + k * np);  // a copy of known size
      else
        std::copy(o.h, o.h + np, Hp + k * np);
    });
  }

  void hessians(const double* z, double* out, double* J, double* H) const override {
    const int n = inputs();
    second_order(z, [&](int k, const auto& o) {
      out[k] = o.a;
      double* Hk = H + k * n * n;
      for (int a = 0; a < n; ++a) {
        J[k * n + a] = o.v[a];
        for (int b = 0; b <= a; ++b) Hk[a * n + b] = Hk[b * n + a] = o.h[packed(a, b)];
      }
    });
  }

 private:
  // The functor on SecondOrderJet inputs seeded at z; write(k, output k's jet) for every output.
  template <class Write>
  void second_order(const double* z, Write&& write) const {
    const int n = inputs(), m = outputs();
    detail::with_width(n, [&]<int N>() {
      using S = SecondOrderJet<N>;
      static_assert(std::is_trivially_copyable_v<S>);
      // The inputs' gradients (unit vectors) and second derivatives (zero) are the same at every
      // point: set once per thread, only the values change. (Seeding them anew, and zeroing the
      // outputs by copying a zero jet into each, cost the lunar Jacobian pass 5%.)
      thread_local std::vector<S> zj = [] {
        std::vector<S> seeds(N);
        for (int a = 0; a < N; ++a) seeds[a] = S::variable(0.0, a);
        return seeds;
      }();
      thread_local std::vector<S> oj;
      for (int a = 0; a < n; ++a) zj[a].a = z[a];
      oj.resize(m);
      std::memset(static_cast<void*>(oj.data()), 0, sizeof(S) * m);  // all-zero bits: the jet 0
      const detail::SeedScope<N> seeds(zj.data(), n);                // on_input_subset knows them by address
      f_(zj.data(), oj.data());
      for (int k = 0; k < m; ++k) write(k, oj[k]);
    });
  }

  F f_;
};

template <class F>
SmoothFunctionPtr make_autodiff(F f, int inputs, int outputs) {
  return std::make_shared<AutoDiffFunction<F>>(std::move(f), inputs, outputs);
}

}  // namespace lobatto
