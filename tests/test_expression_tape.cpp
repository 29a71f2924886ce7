// The expression tape against compiled functors: every operation's value, Jacobian and Hessians
// equal the same expression written in C++ and differentiated by the same automatic
// differentiation; merging, folding and slot reuse change nothing but the cost.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "framework/expression_tape.h"

using namespace lobatto;

namespace {

// Values, Jacobian and packed Hessians of two functions of n inputs at z, entry by entry.
void expect_same(const SmoothFunction& a, const SmoothFunction& b, const std::vector<double>& z, double tol) {
  ASSERT_EQ(a.inputs(), b.inputs());
  ASSERT_EQ(a.outputs(), b.outputs());
  const int n = a.inputs(), m = a.outputs(), np = a.packed_size();
  std::vector<double> va(m), vb(m), ja(m * n), jb(m * n), ha(m * np), hb(m * np);
  a.hessians_packed(z.data(), va.data(), ja.data(), ha.data());
  b.hessians_packed(z.data(), vb.data(), jb.data(), hb.data());
  auto close = [&](double x, double y) {
    return (std::isnan(x) && std::isnan(y)) || std::abs(x - y) <= tol * (1 + std::abs(y));
  };
  for (int k = 0; k < m; ++k) EXPECT_PRED2(close, va[k], vb[k]) << "value " << k;
  for (int k = 0; k < m * n; ++k) EXPECT_PRED2(close, ja[k], jb[k]) << "Jacobian entry " << k;
  for (int k = 0; k < m * np; ++k) EXPECT_PRED2(close, ha[k], hb[k]) << "Hessian entry " << k;
  // The first-derivative pass (another scalar type) gives the same Jacobian.
  std::vector<double> j1(m * n), v1(m);
  a.jacobian(z.data(), v1.data(), j1.data());
  for (int k = 0; k < m * n; ++k) EXPECT_PRED2(close, j1[k], jb[k]) << "first-order Jacobian entry " << k;
  std::vector<double> v0(m);
  a.value(z.data(), v0.data());
  for (int k = 0; k < m; ++k) EXPECT_PRED2(close, v0[k], vb[k]) << "double value " << k;
}

struct UnaryCase {
  TapeOp op;
  const char* name;
};

class TapeUnary : public ::testing::TestWithParam<UnaryCase> {};

// op(0.3 z0 z1 + z2) / z0 for inputs where every op is defined and smooth.
template <class T>
T apply_unary(TapeOp op, const T& x) {
  using std::abs, std::acos, std::asin, std::atan, std::cos, std::cosh, std::exp, std::log, std::sin,
      std::sinh, std::sqrt, std::tan, std::tanh;
  switch (op) {
    case TapeOp::neg:
      return -x;
    case TapeOp::sin:
      return sin(x);
    case TapeOp::cos:
      return cos(x);
    case TapeOp::tan:
      return tan(x);
    case TapeOp::asin:
      return asin(x);
    case TapeOp::acos:
      return acos(x);
    case TapeOp::atan:
      return atan(x);
    case TapeOp::sinh:
      return sinh(x);
    case TapeOp::cosh:
      return cosh(x);
    case TapeOp::tanh:
      return tanh(x);
    case TapeOp::exp:
      return exp(x);
    case TapeOp::log:
      return log(x);
    case TapeOp::sqrt:
      return sqrt(x);
    case TapeOp::abs:
      return abs(x);
    case TapeOp::square:
      return x * x;
    default:
      throw std::logic_error("not unary");
  }
}

TEST_P(TapeUnary, EqualsTheCompiledExpression) {
  const TapeOp op = GetParam().op;
  ExpressionTape t(3);
  const int z0 = t.input(0), z1 = t.input(1), z2 = t.input(2);
  const int inner =
      t.binary(TapeOp::add, t.binary(TapeOp::mul, t.binary(TapeOp::mul, t.constant(0.3), z0), z1), z2);
  t.finish({t.binary(TapeOp::div, t.unary(op, inner), z0)});
  auto tape = make_tape_function(std::make_shared<ExpressionTape>(t));
  auto compiled = make_autodiff(
      [op](const auto* z, auto* out) {
        using T = std::remove_cv_t<std::remove_pointer_t<decltype(z)>>;
        const T inner = 0.3 * z[0] * z[1] + z[2];
        out[0] = apply_unary(op, inner) / z[0];
      },
      3, 1);
  // inner = 0.3 * 0.7 * 0.5 + 0.2 = 0.305: inside every domain (asin, acos, log, sqrt).
  expect_same(*tape, *compiled, {0.7, 0.5, 0.2}, 1e-14);
  expect_same(*tape, *compiled, {1.3, -0.4, 0.1}, 1e-14);  // inner < 0 for abs; log/sqrt give NaN in both
}

INSTANTIATE_TEST_SUITE_P(EveryUnaryOperation, TapeUnary,
                         ::testing::Values(UnaryCase{TapeOp::neg, "neg"}, UnaryCase{TapeOp::sin, "sin"},
                                           UnaryCase{TapeOp::cos, "cos"}, UnaryCase{TapeOp::tan, "tan"},
                                           UnaryCase{TapeOp::asin, "asin"}, UnaryCase{TapeOp::acos, "acos"},
                                           UnaryCase{TapeOp::atan, "atan"}, UnaryCase{TapeOp::sinh, "sinh"},
                                           UnaryCase{TapeOp::cosh, "cosh"}, UnaryCase{TapeOp::tanh, "tanh"},
                                           UnaryCase{TapeOp::exp, "exp"}, UnaryCase{TapeOp::log, "log"},
                                           UnaryCase{TapeOp::sqrt, "sqrt"}, UnaryCase{TapeOp::abs, "abs"},
                                           UnaryCase{TapeOp::square, "square"}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Tape, BinaryOperationsEqualTheCompiledExpressions) {
  ExpressionTape t(3);
  const int a = t.input(0), b = t.input(1), c = t.input(2);
  t.finish({t.binary(TapeOp::add, a, b), t.binary(TapeOp::sub, a, c), t.binary(TapeOp::mul, b, c),
            t.binary(TapeOp::div, a, c), t.binary(TapeOp::pow, b, c), t.binary(TapeOp::atan2, a, b),
            t.binary(TapeOp::fmin, a, c), t.binary(TapeOp::fmax, a, c), t.binary(TapeOp::hypot, a, b),
            t.binary(TapeOp::pow, a, t.constant(3.5)), t.binary(TapeOp::sub, t.constant(2.0), c),
            t.binary(TapeOp::div, t.constant(2.0), c), t.binary(TapeOp::pow, b, t.constant(0.5)),
            t.binary(TapeOp::pow, b, t.constant(2.0)), t.binary(TapeOp::mul, a, t.constant(-3.0))});
  auto tape = make_tape_function(std::make_shared<ExpressionTape>(t));
  auto compiled = make_autodiff(
      [](const auto* z, auto* out) {
        using std::atan2, std::fmax, std::fmin, std::hypot, std::pow, std::sqrt;
        out[0] = z[0] + z[1];
        out[1] = z[0] - z[2];
        out[2] = z[1] * z[2];
        out[3] = z[0] / z[2];
        out[4] = pow(z[1], z[2]);
        out[5] = atan2(z[0], z[1]);
        out[6] = fmin(z[0], z[2]);
        out[7] = fmax(z[0], z[2]);
        out[8] = hypot(z[0], z[1]);
        out[9] = pow(z[0], 3.5);
        out[10] = 2.0 - z[2];
        out[11] = 2.0 / z[2];
        out[12] = sqrt(z[1]);
        out[13] = z[1] * z[1];
        out[14] = z[0] * -3.0;
      },
      3, 15);
  expect_same(*tape, *compiled, {0.7, 1.5, 1.2}, 1e-14);
  expect_same(*tape, *compiled, {1.4, 0.5, 0.9}, 1e-14);
}

TEST(Tape, ComparisonsAreZeroOneWithoutDerivativesAndIfElseTakesOneBranch) {
  ExpressionTape t(2);
  const int x = t.input(0), y = t.input(1);
  const int above = t.binary(TapeOp::gt, x, y);
  t.finish({above, t.if_else(above, t.binary(TapeOp::mul, x, x), t.unary(TapeOp::sin, y))});
  auto f = make_tape_function(std::make_shared<ExpressionTape>(t));
  std::vector<double> v(2), J(4), H(2 * 3);
  const std::vector<double> z1 = {2.0, 1.0};
  f->hessians_packed(z1.data(), v.data(), J.data(), H.data());
  EXPECT_EQ(v[0], 1.0);
  EXPECT_EQ(J[0], 0.0);
  EXPECT_EQ(J[1], 0.0);
  EXPECT_EQ(v[1], 4.0);
  EXPECT_EQ(J[2], 4.0);  // d(x^2)/dx
  EXPECT_EQ(J[3], 0.0);
  EXPECT_EQ(H[3 + SmoothFunction::packed(0, 0)], 2.0);
  const std::vector<double> z2 = {0.5, 1.0};
  f->hessians_packed(z2.data(), v.data(), J.data(), H.data());
  EXPECT_EQ(v[0], 0.0);
  EXPECT_DOUBLE_EQ(v[1], std::sin(1.0));
  EXPECT_EQ(J[2], 0.0);
  EXPECT_DOUBLE_EQ(J[3], std::cos(1.0));
  EXPECT_DOUBLE_EQ(H[3 + SmoothFunction::packed(1, 1)], -std::sin(1.0));
}

TEST(Tape, IdenticalNodesAreMergedAndConstantsFolded) {
  ExpressionTape t(2);
  const int x = t.input(0), y = t.input(1);
  EXPECT_EQ(t.input(0), x);
  EXPECT_EQ(t.binary(TapeOp::mul, x, y), t.binary(TapeOp::mul, y, x));
  EXPECT_EQ(t.unary(TapeOp::sin, x), t.unary(TapeOp::sin, x));
  const int folded = t.binary(TapeOp::mul, t.constant(2.0), t.unary(TapeOp::sqrt, t.constant(16.0)));
  ASSERT_TRUE(t.is_constant(folded));
  EXPECT_EQ(t.constant_value(folded), 8.0);
  EXPECT_EQ(t.binary(TapeOp::mul, x, t.constant(1.0)), x);
  EXPECT_EQ(t.binary(TapeOp::add, t.constant(0.0), x), x);
  EXPECT_EQ(t.if_else(t.constant(1.0), x, y), x);
  // sin(x*y) + sin(y*x): the product and the sine once each, the sum of two equal nodes.
  const int s = t.binary(TapeOp::add, t.unary(TapeOp::sin, t.binary(TapeOp::mul, x, y)),
                         t.unary(TapeOp::sin, t.binary(TapeOp::mul, y, x)));
  t.finish({s});
  EXPECT_EQ(t.steps(), 5);  // x, y, x*y, sin, +
}

TEST(Tape, DeadValuesGiveUpTheirSlots) {
  // A chain of 200 operations needs a handful of working slots, not 200.
  ExpressionTape t(1);
  int v = t.input(0);
  for (int k = 0; k < 200; ++k)
    v = t.unary(k % 2 ? TapeOp::sin : TapeOp::exp, t.binary(TapeOp::mul, v, t.constant(0.5)));
  t.finish({v});
  EXPECT_EQ(t.steps(), 401);
  EXPECT_LE(t.slots(), 2);
  auto f = make_tape_function(std::make_shared<ExpressionTape>(t));
  auto compiled = make_autodiff(
      [](const auto* z, auto* out) {
        using std::exp, std::sin;
        auto v = z[0];
        for (int k = 0; k < 200; ++k) v = k % 2 ? sin(v * 0.5) : exp(v * 0.5);
        out[0] = v;
      },
      1, 1);
  expect_same(*f, *compiled, {0.3}, 1e-13);
}

TEST(Tape, OutputsMayRepeatAndBeConstantsOrInputs) {
  ExpressionTape t(2);
  const int x = t.input(1);
  t.finish({t.constant(3.0), x, x});
  auto f = make_tape_function(std::make_shared<ExpressionTape>(t));
  std::vector<double> v(3), J(6), H(3 * 3);
  const std::vector<double> z = {5.0, 7.0};
  f->hessians_packed(z.data(), v.data(), J.data(), H.data());
  EXPECT_EQ(v, (std::vector<double>{3.0, 7.0, 7.0}));
  EXPECT_EQ(J, (std::vector<double>{0, 0, 0, 1, 0, 1}));
  for (double h : H) EXPECT_EQ(h, 0.0);
}

TEST(Tape, OperationNamesOfTheProblemFormat) {
  TapeOp op;
  int arity = 0;
  ASSERT_TRUE(tape_op_from_name("atan2", op, arity));
  EXPECT_EQ(op, TapeOp::atan2);
  EXPECT_EQ(arity, 2);
  ASSERT_TRUE(tape_op_from_name("if_else", op, arity));
  EXPECT_EQ(arity, 3);
  EXPECT_FALSE(tape_op_from_name("square", op, arity));  // internal: the format writes pow(x, 2)
  EXPECT_FALSE(tape_op_from_name("sine", op, arity));
}

}  // namespace
