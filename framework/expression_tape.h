// A function given as an expression graph instead of C++ code (a problem file's, or a problem
// built in Python): a tape of operations evaluated for double and for every derivative type the
// engine uses, so its Jacobian and Hessians come from the same automatic differentiation as a
// compiled functor's. Nothing is compiled, and nothing calls back into Python.
#pragma once

#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "framework/smooth_function.h"

namespace lobatto {

enum class TapeOp : std::uint8_t {
  input,     // z[a]
  constant,  // value
  add,
  sub,
  mul,
  div,
  pow,
  atan2,
  fmin,
  fmax,
  hypot,  // (a, b)
  neg,
  sin,
  cos,
  tan,
  asin,
  acos,
  atan,
  sinh,
  cosh,
  tanh,
  exp,
  log,
  sqrt,
  abs,
  square,  // (a)
  lt,
  le,
  gt,
  ge,       // (a, b): 1 or 0, derivative 0
  if_else,  // (a, b, c): b where a != 0, else c
  // An operand that is a constant: a + value, a * value, value - a, a / value, value / a, a^value.
  add_constant,
  mul_constant,
  constant_minus,
  div_constant,
  constant_div,
  pow_constant,
};

// The operation of a name in a problem file ("add", "sin", ...); false for an unknown name.
bool tape_op_from_name(const std::string& name, TapeOp& op, int& arity);

class ExpressionTape {
 public:
  explicit ExpressionTape(int inputs) : inputs_(inputs) {}

  // Each returns the node's index. Identical nodes are merged and operations on constants folded,
  // so a graph's common subexpressions are evaluated once.
  int input(int index);
  int constant(double value);
  int unary(TapeOp op, int a);
  int binary(TapeOp op, int a, int b);
  int if_else(int condition, int then_value, int else_value);
  // Fixes the outputs and orders the evaluation: only the nodes they need, in working slots reused
  // once a value is dead (a derivative type's values are hundreds of bytes).
  void finish(std::vector<int> outputs);

  int inputs() const { return inputs_; }
  int outputs() const { return static_cast<int>(outputs_.size()); }
  int slots() const { return slots_; }
  int steps() const { return static_cast<int>(program_.size()); }
  bool is_constant(int node) const { return nodes_.at(node).op == TapeOp::constant; }
  double constant_value(int node) const { return nodes_.at(node).value; }
  // The value of a tape without inputs (a bound written as an expression of settings).
  double constant_output(int k) const;

  // out[k] for every output; work has slots() entries.
  template <class T>
  void evaluate(const T* z, T* out, T* work) const;

 private:
  struct Node {
    TapeOp op;
    int a = -1, b = -1, c = -1;
    double value = 0;
  };
  struct Step {
    TapeOp op;
    int result, a, b, c;  // slots (a: the input's index for TapeOp::input)
    double value;
  };
  int add(Node n);

  int inputs_;
  std::vector<Node> nodes_;
  std::map<std::tuple<TapeOp, int, int, int, std::uint64_t>, int> index_;
  std::vector<int> outputs_;
  std::vector<Step> program_;
  std::vector<int> output_slots_;
  int slots_ = 0;
};

// The tape as a SmoothFunction of its inputs (value, Jacobian, Hessians).
SmoothFunctionPtr make_tape_function(std::shared_ptr<const ExpressionTape> tape);

// ----- implementation of the template -----

namespace detail {
template <class T>
double tape_value(const T& x) {
  if constexpr (std::is_same_v<T, double>)
    return x;
  else
    return x.a;
}
}  // namespace detail

template <class T>
void ExpressionTape::evaluate(const T* z, T* out, T* w) const {
  using std::abs, std::acos, std::asin, std::atan, std::atan2, std::cos, std::cosh, std::exp, std::fmax,
      std::fmin, std::hypot, std::log, std::pow, std::sin, std::sinh, std::sqrt, std::tan, std::tanh;
  for (const Step& s : program_) {
    T& r = w[s.result];
    switch (s.op) {
      case TapeOp::input:
        r = z[s.a];
        break;
      case TapeOp::constant:
        r = T(s.value);
        break;
      case TapeOp::add:
        r = w[s.a] + w[s.b];
        break;
      case TapeOp::sub:
        r = w[s.a] - w[s.b];
        break;
      case TapeOp::mul:
        r = w[s.a] * w[s.b];
        break;
      case TapeOp::div:
        r = w[s.a] / w[s.b];
        break;
      case TapeOp::pow:
        r = pow(w[s.a], w[s.b]);
        break;
      case TapeOp::atan2:
        r = atan2(w[s.a], w[s.b]);
        break;
      case TapeOp::fmin:
        r = fmin(w[s.a], w[s.b]);
        break;
      case TapeOp::fmax:
        r = fmax(w[s.a], w[s.b]);
        break;
      case TapeOp::hypot:
        r = hypot(w[s.a], w[s.b]);
        break;
      case TapeOp::neg:
        r = -w[s.a];
        break;
      case TapeOp::sin:
        r = sin(w[s.a]);
        break;
      case TapeOp::cos:
        r = cos(w[s.a]);
        break;
      case TapeOp::tan:
        r = tan(w[s.a]);
        break;
      case TapeOp::asin:
        r = asin(w[s.a]);
        break;
      case TapeOp::acos:
        r = acos(w[s.a]);
        break;
      case TapeOp::atan:
        r = atan(w[s.a]);
        break;
      case TapeOp::sinh:
        r = sinh(w[s.a]);
        break;
      case TapeOp::cosh:
        r = cosh(w[s.a]);
        break;
      case TapeOp::tanh:
        r = tanh(w[s.a]);
        break;
      case TapeOp::exp:
        r = exp(w[s.a]);
        break;
      case TapeOp::log:
        r = log(w[s.a]);
        break;
      case TapeOp::sqrt:
        r = sqrt(w[s.a]);
        break;
      case TapeOp::abs:
        r = abs(w[s.a]);
        break;
      case TapeOp::square:
        r = w[s.a] * w[s.a];
        break;
      case TapeOp::lt:
        r = T(detail::tape_value(w[s.a]) < detail::tape_value(w[s.b]) ? 1.0 : 0.0);
        break;
      case TapeOp::le:
        r = T(detail::tape_value(w[s.a]) <= detail::tape_value(w[s.b]) ? 1.0 : 0.0);
        break;
      case TapeOp::gt:
        r = T(detail::tape_value(w[s.a]) > detail::tape_value(w[s.b]) ? 1.0 : 0.0);
        break;
      case TapeOp::ge:
        r = T(detail::tape_value(w[s.a]) >= detail::tape_value(w[s.b]) ? 1.0 : 0.0);
        break;
      case TapeOp::if_else:
        r = detail::tape_value(w[s.a]) != 0.0 ? w[s.b] : w[s.c];
        break;
      case TapeOp::add_constant:
        r = w[s.a] + s.value;
        break;
      case TapeOp::mul_constant:
        r = w[s.a] * s.value;
        break;
      case TapeOp::constant_minus:
        r = s.value - w[s.a];
        break;
      case TapeOp::div_constant:
        r = w[s.a] / s.value;
        break;
      case TapeOp::constant_div:
        r = s.value / w[s.a];
        break;
      case TapeOp::pow_constant:
        r = pow(w[s.a], s.value);
        break;
    }
  }
  for (size_t k = 0; k < output_slots_.size(); ++k) out[k] = w[output_slots_[k]];
}

}  // namespace lobatto
