#include "framework/expression_tape.h"

#include <algorithm>
#include <bit>
#include <stdexcept>

namespace lobatto {

namespace {

struct OpName {
  const char* name;
  TapeOp op;
  int arity;
};
constexpr OpName kOps[] = {
    {"add", TapeOp::add, 2},         {"sub", TapeOp::sub, 2},   {"mul", TapeOp::mul, 2},
    {"div", TapeOp::div, 2},         {"pow", TapeOp::pow, 2},   {"atan2", TapeOp::atan2, 2},
    {"fmin", TapeOp::fmin, 2},       {"fmax", TapeOp::fmax, 2}, {"hypot", TapeOp::hypot, 2},
    {"neg", TapeOp::neg, 1},         {"sin", TapeOp::sin, 1},   {"cos", TapeOp::cos, 1},
    {"tan", TapeOp::tan, 1},         {"asin", TapeOp::asin, 1}, {"acos", TapeOp::acos, 1},
    {"atan", TapeOp::atan, 1},       {"sinh", TapeOp::sinh, 1}, {"cosh", TapeOp::cosh, 1},
    {"tanh", TapeOp::tanh, 1},       {"exp", TapeOp::exp, 1},   {"log", TapeOp::log, 1},
    {"sqrt", TapeOp::sqrt, 1},       {"abs", TapeOp::abs, 1},   {"lt", TapeOp::lt, 2},
    {"le", TapeOp::le, 2},           {"gt", TapeOp::gt, 2},     {"ge", TapeOp::ge, 2},
    {"if_else", TapeOp::if_else, 3},
};

bool is_binary(TapeOp op) {
  switch (op) {
    case TapeOp::add:
    case TapeOp::sub:
    case TapeOp::mul:
    case TapeOp::div:
    case TapeOp::pow:
    case TapeOp::atan2:
    case TapeOp::fmin:
    case TapeOp::fmax:
    case TapeOp::hypot:
    case TapeOp::lt:
    case TapeOp::le:
    case TapeOp::gt:
    case TapeOp::ge:
      return true;
    default:
      return false;
  }
}

}  // namespace

bool tape_op_from_name(const std::string& name, TapeOp& op, int& arity) {
  for (const auto& o : kOps)
    if (name == o.name) {
      op = o.op;
      arity = o.arity;
      return true;
    }
  return false;
}

int ExpressionTape::add(Node n) {
  const auto key = std::make_tuple(n.op, n.a, n.b, n.c, std::bit_cast<std::uint64_t>(n.value));
  auto it = index_.find(key);
  if (it != index_.end()) return it->second;
  nodes_.push_back(n);
  const int id = static_cast<int>(nodes_.size()) - 1;
  index_.emplace(key, id);
  return id;
}

int ExpressionTape::input(int index) {
  if (index < 0 || index >= inputs_) throw std::out_of_range("tape input " + std::to_string(index));
  return add({TapeOp::input, index});
}

int ExpressionTape::constant(double value) { return add({TapeOp::constant, -1, -1, -1, value}); }

int ExpressionTape::unary(TapeOp op, int a) {
  const Node x = nodes_.at(a);
  if (x.op == TapeOp::constant) {
    double v = x.value;
    switch (op) {
      case TapeOp::neg:
        v = -v;
        break;
      case TapeOp::sin:
        v = std::sin(v);
        break;
      case TapeOp::cos:
        v = std::cos(v);
        break;
      case TapeOp::tan:
        v = std::tan(v);
        break;
      case TapeOp::asin:
        v = std::asin(v);
        break;
      case TapeOp::acos:
        v = std::acos(v);
        break;
      case TapeOp::atan:
        v = std::atan(v);
        break;
      case TapeOp::sinh:
        v = std::sinh(v);
        break;
      case TapeOp::cosh:
        v = std::cosh(v);
        break;
      case TapeOp::tanh:
        v = std::tanh(v);
        break;
      case TapeOp::exp:
        v = std::exp(v);
        break;
      case TapeOp::log:
        v = std::log(v);
        break;
      case TapeOp::sqrt:
        v = std::sqrt(v);
        break;
      case TapeOp::abs:
        v = std::abs(v);
        break;
      case TapeOp::square:
        v = v * v;
        break;
      default:
        throw std::logic_error("not a unary tape operation");
    }
    return constant(v);
  }
  if (op == TapeOp::neg) return add({TapeOp::mul_constant, a, -1, -1, -1.0});
  return add({op, a});
}

int ExpressionTape::binary(TapeOp op, int a, int b) {
  if (!is_binary(op)) throw std::logic_error("not a binary tape operation");
  const Node x = nodes_.at(a), y = nodes_.at(b);
  const bool cx = x.op == TapeOp::constant, cy = y.op == TapeOp::constant;
  if (cx && cy) {
    const double u = x.value, v = y.value;
    switch (op) {
      case TapeOp::add:
        return constant(u + v);
      case TapeOp::sub:
        return constant(u - v);
      case TapeOp::mul:
        return constant(u * v);
      case TapeOp::div:
        return constant(u / v);
      case TapeOp::pow:
        return constant(std::pow(u, v));
      case TapeOp::atan2:
        return constant(std::atan2(u, v));
      case TapeOp::fmin:
        return constant(std::fmin(u, v));
      case TapeOp::fmax:
        return constant(std::fmax(u, v));
      case TapeOp::hypot:
        return constant(std::hypot(u, v));
      case TapeOp::lt:
        return constant(u < v ? 1.0 : 0.0);
      case TapeOp::le:
        return constant(u <= v ? 1.0 : 0.0);
      case TapeOp::gt:
        return constant(u > v ? 1.0 : 0.0);
      case TapeOp::ge:
        return constant(u >= v ? 1.0 : 0.0);
      default:
        break;
    }
  }
  // An operand that is a constant: a cheaper operation on the other one (a derivative type times a
  // number is one multiply per entry, times another derivative type a product rule).
  if (cy) {
    const double v = y.value;
    switch (op) {
      case TapeOp::add:
        return v == 0.0 ? a : add({TapeOp::add_constant, a, -1, -1, v});
      case TapeOp::sub:
        return v == 0.0 ? a : add({TapeOp::add_constant, a, -1, -1, -v});
      case TapeOp::mul:
        if (v == 1.0) return a;
        if (v == 0.0) return constant(0.0);
        return add({TapeOp::mul_constant, a, -1, -1, v});
      case TapeOp::div:
        return v == 1.0 ? a : add({TapeOp::div_constant, a, -1, -1, v});
      case TapeOp::pow:
        if (v == 1.0) return a;
        if (v == 0.0) return constant(1.0);
        if (v == 2.0) return add({TapeOp::square, a});
        if (v == 0.5) return add({TapeOp::sqrt, a});
        return add({TapeOp::pow_constant, a, -1, -1, v});
      default:
        break;
    }
  }
  if (cx) {
    const double u = x.value;
    switch (op) {
      case TapeOp::add:
        return u == 0.0 ? b : add({TapeOp::add_constant, b, -1, -1, u});
      case TapeOp::sub:
        return u == 0.0 ? unary(TapeOp::neg, b) : add({TapeOp::constant_minus, b, -1, -1, u});
      case TapeOp::mul:
        if (u == 1.0) return b;
        if (u == 0.0) return constant(0.0);
        return add({TapeOp::mul_constant, b, -1, -1, u});
      case TapeOp::div:
        return add({TapeOp::constant_div, b, -1, -1, u});
      default:
        break;
    }
  }
  if (op == TapeOp::mul && a == b) return add({TapeOp::square, a});
  // Commutative operations in one order, so that x*y and y*x are one node.
  if ((op == TapeOp::add || op == TapeOp::mul || op == TapeOp::fmin || op == TapeOp::fmax ||
       op == TapeOp::hypot) &&
      b < a)
    std::swap(a, b);
  return add({op, a, b});
}

int ExpressionTape::if_else(int condition, int then_value, int else_value) {
  const Node c = nodes_.at(condition);
  nodes_.at(then_value);
  nodes_.at(else_value);
  if (c.op == TapeOp::constant) return c.value != 0.0 ? then_value : else_value;
  if (then_value == else_value) return then_value;
  return add({TapeOp::if_else, condition, then_value, else_value});
}

void ExpressionTape::finish(std::vector<int> outputs) {
  for (int o : outputs) nodes_.at(o);
  outputs_ = std::move(outputs);
  const int n = static_cast<int>(nodes_.size());
  auto operands = [&](const Node& d) {
    std::vector<int> r;
    if (d.op == TapeOp::input || d.op == TapeOp::constant) return r;
    for (int k : {d.a, d.b, d.c})
      if (k >= 0) r.push_back(k);
    return r;
  };
  // The nodes the outputs need; each node's arguments come before it, so one backward sweep.
  std::vector<bool> needed(n, false);
  for (int o : outputs_) needed[o] = true;
  for (int i = n - 1; i >= 0; --i)
    if (needed[i])
      for (int k : operands(nodes_[i])) needed[k] = true;
  // Last use of each node (outputs live to the end), then slots by a free list.
  constexpr int kEnd = 1 << 30;
  std::vector<int> last(n, -1);
  for (int i = 0; i < n; ++i)
    if (needed[i])
      for (int k : operands(nodes_[i])) last[k] = std::max(last[k], i);
  for (int o : outputs_) last[o] = kEnd;
  std::vector<int> slot(n, -1), free_slots;
  program_.clear();
  slots_ = 0;
  for (int i = 0; i < n; ++i) {
    if (!needed[i]) continue;
    const Node& d = nodes_[i];
    Step s{d.op, -1, -1, -1, -1, d.value};
    if (d.op == TapeOp::input)
      s.a = d.a;
    else if (d.op != TapeOp::constant) {
      s.a = d.a >= 0 ? slot[d.a] : -1;
      s.b = d.b >= 0 ? slot[d.b] : -1;
      s.c = d.c >= 0 ? slot[d.c] : -1;
    }
    if (free_slots.empty()) {
      s.result = slots_++;
    } else {
      s.result = free_slots.back();
      free_slots.pop_back();
    }
    slot[i] = s.result;
    program_.push_back(s);
    // Operands whose last use this was free their slots for later steps (not for this one's result).
    for (int k : operands(d))
      if (last[k] == i && slot[k] >= 0) {
        free_slots.push_back(slot[k]);
        slot[k] = -2;  // freed once even when an operand appears twice
      }
  }
  output_slots_.clear();
  for (int o : outputs_) output_slots_.push_back(slot[o]);
}

double ExpressionTape::constant_output(int k) const {
  if (inputs_ != 0) throw std::logic_error("constant_output of a tape with inputs");
  std::vector<double> w(std::max(slots_, 1)), out(outputs_.size());
  evaluate<double>(nullptr, out.data(), w.data());
  return out.at(k);
}

namespace {

struct TapeFunctor {
  std::shared_ptr<const ExpressionTape> tape;
  template <class T>
  void operator()(const T* z, T* out) const {
    thread_local std::vector<T> work;
    if (work.size() < static_cast<size_t>(tape->slots())) work.resize(tape->slots());
    tape->evaluate(z, out, work.data());
  }
};

}  // namespace

SmoothFunctionPtr make_tape_function(std::shared_ptr<const ExpressionTape> tape) {
  const int n = tape->inputs(), m = tape->outputs();
  return make_autodiff(TapeFunctor{std::move(tape)}, n, m);
}

}  // namespace lobatto
