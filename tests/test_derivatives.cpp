// Exact Jacobian, objective gradient and Hessian of the Lagrangian against central finite
// differences, for every registered problem and every transcription (radau with mixed degrees). Grows
// automatically as problems are registered.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "framework/registry.h"
#include "framework/solve.h"
#include "tests/derivative_check.h"
#include "transcriptions/collocation_nlp.h"

using namespace lobatto;

namespace {

struct Case {
  std::string problem, transcription;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.problem << "/" << c.transcription; }

std::vector<Case> all_cases() {
  std::vector<Case> r;
  for (const auto* p : problem_registry().list())
    for (const auto* t : transcription_registry().list()) r.push_back({p->name, t->name});
  return r;
}

// A test name of the case: its problem and transcription, letters and digits only.
std::string test_name(const ::testing::TestParamInfo<Case>& info) {
  std::string s = info.param.problem + "_" + info.param.transcription;
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

class Derivatives : public ::testing::TestWithParam<Case> {};

// The case's problem (its first case, if any) with `segments` per phase, transcribed.
std::unique_ptr<TranscribedNlp> transcribed(const Case& c, int segments) {
  SolveRequest req;
  req.problem = c.problem;
  const ProblemInfo info = find_problem(c.problem);
  if (!info.cases.empty()) req.case_name = info.cases.front().name;
  Problem problem = build_problem(req);
  const auto transcription = make_transcription(c.transcription);
  for (int i = 0; i < problem.num_phases(); ++i) {
    problem.phase(i).segments(segments);
    // A transcription of a degree per segment gets different ones (3, 6, 3, ...): the chain and
    // the structure must hold across segments of different shapes.
    std::vector<int> degrees;
    for (int s = 0; s < segments; ++s) degrees.push_back(s % 2 ? 6 : 3);
    if (transcription->default_degree() > 0) problem.phase(i).segment_degrees(degrees);
  }
  return transcription->transcribe(problem);
}

TEST_P(Derivatives, MatchFiniteDifferences) {
  const Case c = GetParam();
  auto nlp = transcribed(c, 2);
  test::expect_derivatives_match_finite_differences(*nlp, c.problem + "/" + c.transcription);
}

// Parallel evaluation changes who computes each point, not the arithmetic: values, Jacobian and
// Hessian with 2 and 3 threads are bitwise those of 1 (segments run in parallel, but what they
// share is added in segment order).
TEST_P(Derivatives, IndependentOfThreadCount) {
  auto nlp = transcribed(GetParam(), 5);
  const std::vector<double> x = nlp->initial_point();
  std::vector<double> lambda(nlp->num_constraints());
  for (size_t j = 0; j < lambda.size(); ++j) lambda[j] = std::sin(1.0 + j);
  auto evaluate = [&](int threads) {
    nlp->threads = threads;
    std::vector<double> g(nlp->num_constraints()), jv(nlp->jacobian_nonzeros()), hv(nlp->hessian_nonzeros()),
        grad(nlp->num_variables());
    nlp->constraints(x.data(), g.data());
    nlp->jacobian(x.data(), jv.data());
    nlp->objective_gradient(x.data(), grad.data());
    nlp->hessian(x.data(), 0.7, lambda.data(), hv.data());
    g.insert(g.end(), jv.begin(), jv.end());
    g.insert(g.end(), grad.begin(), grad.end());
    g.insert(g.end(), hv.begin(), hv.end());
    g.push_back(nlp->objective(x.data()));
    return g;
  };
  const auto serial = evaluate(1);
  EXPECT_EQ(evaluate(2), serial);
  EXPECT_EQ(evaluate(3), serial);
}

// With the hint Ipopt gives (a Hessian follows every Jacobian), the Jacobian's pass computes the
// points' second derivatives and the Hessian's reuses them: the Hessian is bitwise the one computed
// on its own, the Jacobian agrees with the first-order one to rounding, constraint values in
// between change neither, and a Hessian asked at another point than the last Jacobian is
// evaluated there, not taken from the cache.
TEST_P(Derivatives, HessianAfterJacobianReusesThePointsExactly) {
  auto nlp = transcribed(GetParam(), 5);
  auto reference = transcribed(GetParam(), 5);
  const std::vector<double> x = nlp->initial_point();
  std::vector<double> x2 = x;
  for (size_t i = 0; i < x2.size(); ++i) x2[i] += 1e-6 * std::cos(0.3 * i) * std::max(1.0, std::abs(x2[i]));
  std::vector<double> lambda(nlp->num_constraints());
  for (size_t j = 0; j < lambda.size(); ++j) lambda[j] = std::sin(1.0 + j);
  const int nj = nlp->jacobian_nonzeros(), nh = nlp->hessian_nonzeros();
  auto hessian = [&](TranscribedNlp& n, const std::vector<double>& at) {
    std::vector<double> h(nh);
    n.hessian(at.data(), 0.7, lambda.data(), h.data());
    return h;
  };
  auto jacobian = [&](TranscribedNlp& n, const std::vector<double>& at) {
    std::vector<double> j(nj);
    n.jacobian(at.data(), j.data());
    return j;
  };
  nlp->expect_hessian_with_jacobian(true);
  const auto j_shared = jacobian(*nlp, x);
  EXPECT_EQ(hessian(*nlp, x), hessian(*reference, x));
  const auto j_first = jacobian(*reference, x);
  double scale = 1.0;
  for (double v : j_first) scale = std::max(scale, std::abs(v));
  for (int k = 0; k < nj; ++k) EXPECT_NEAR(j_shared[k], j_first[k], 1e-13 * scale) << k;
  // Constraint values (here or elsewhere) between the Jacobian and the Hessian leave both as
  // computed on their own.
  jacobian(*nlp, x);
  std::vector<double> g(nlp->num_constraints()), g_reference(g.size());
  for (const std::vector<double>* at : std::initializer_list<const std::vector<double>*>{&x2, &x}) {
    nlp->constraints(at->data(), g.data());
    reference->constraints(at->data(), g_reference.data());
    EXPECT_EQ(g, g_reference);
  }
  EXPECT_EQ(hessian(*nlp, x), hessian(*reference, x));
  jacobian(*nlp, x);
  const auto h2 = hessian(*nlp, x2), h2_reference = hessian(*reference, x2);
  for (int k = 0; k < nh; ++k) ASSERT_TRUE(std::isfinite(h2_reference[k])) << k;
  EXPECT_EQ(h2, h2_reference);
}

// Scaled as they are formed (what ScaledNlp asks for): the same numbers as the unscaled
// derivatives multiplied by the factors afterwards, with factors spread over six decades so that
// a factor applied to the wrong entry, twice or not at all shows. A Jacobian entry has one term,
// multiplied by the same product of factors either way: the same bits. A Hessian entry is a sum
// of terms, each scaled before the sum: the same to rounding of the terms, whose size is bounded
// by the largest unscaled entry times the entry's factor.
void expect_scaled_as_formed(TranscribedNlp& nlp) {
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  const std::vector<double> x = nlp.initial_point();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> decade(-3, 3);
  std::vector<double> row(m), col(n), lambda(m);
  for (double& r : row) r = std::pow(10.0, decade(rng));
  for (double& c : col) c = std::pow(10.0, decade(rng));
  for (int j = 0; j < m; ++j) lambda[j] = std::sin(1.0 + j);
  for (const bool with_hint : {false, true}) {
    nlp.expect_hessian_with_jacobian(with_hint);
    std::vector<double> j_plain(nlp.jacobian_nonzeros()), j_after(j_plain.size()), j_formed(j_plain.size());
    std::vector<double> h_plain(nlp.hessian_nonzeros()), h_formed(h_plain.size());
    nlp.jacobian(x.data(), j_plain.data());
    for (size_t k = 0; k < j_plain.size(); ++k)
      j_after[k] = j_plain[k] * (row[nlp.jacobian_rows()[k]] * col[nlp.jacobian_cols()[k]]);
    nlp.hessian(x.data(), 0.7, lambda.data(), h_plain.data());
    ASSERT_TRUE(nlp.scaled_jacobian(x.data(), row.data(), col.data(), j_formed.data()));
    ASSERT_TRUE(nlp.scaled_hessian(x.data(), 0.7, lambda.data(), col.data(), h_formed.data()));
    EXPECT_EQ(j_formed, j_after);
    double hmax = 0;
    for (double v : h_plain) hmax = std::max(hmax, std::abs(v));
    for (size_t k = 0; k < h_plain.size(); ++k) {
      const double f = col[nlp.hessian_rows()[k]] * col[nlp.hessian_cols()[k]];
      EXPECT_NEAR(h_formed[k], h_plain[k] * f, 1e-12 * f * hmax) << "Hessian entry " << k;
    }
    // And the unscaled evaluations after them are unscaled again.
    std::vector<double> j_again(j_plain.size()), h_again(h_plain.size());
    nlp.jacobian(x.data(), j_again.data());
    nlp.hessian(x.data(), 0.7, lambda.data(), h_again.data());
    EXPECT_EQ(j_again, j_plain);
    EXPECT_EQ(h_again, h_plain);
  }
}

// The passes assign most entries instead of zeroing all and adding (CollocationNlp's jac_added_):
// whatever the back end's arrays held before (its last iterate's values), every entry is written.
void expect_every_entry_written(TranscribedNlp& nlp) {
  const std::vector<double> x = nlp.initial_point();
  std::vector<double> lambda(nlp.num_constraints());
  for (size_t j = 0; j < lambda.size(); ++j) lambda[j] = std::cos(2.0 + j);
  for (const bool with_hint : {false, true}) {
    nlp.expect_hessian_with_jacobian(with_hint);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<double> j0(nlp.jacobian_nonzeros(), 0.0), jn(j0.size(), nan);
    std::vector<double> h0(nlp.hessian_nonzeros(), 0.0), hn(h0.size(), nan);
    nlp.jacobian(x.data(), j0.data());
    nlp.jacobian(x.data(), jn.data());
    nlp.hessian(x.data(), 0.7, lambda.data(), h0.data());
    nlp.hessian(x.data(), 0.7, lambda.data(), hn.data());
    EXPECT_EQ(jn, j0);
    EXPECT_EQ(hn, h0);
  }
}

// The Hessian of the Lagrangian is linear in (sigma, lambda), and the passes evaluated in turn at
// one x with other multipliers must not reuse anything that depends on the last ones (the points'
// and endpoint blocks' second derivatives are cached by x alone). Doubling the multipliers doubles
// every product and sum exactly, so that case is compared bit for bit; a sum of two multiplier
// sets agrees to the rounding of its terms.
void expect_linear_in_multipliers(TranscribedNlp& nlp) {
  const std::vector<double> x = nlp.initial_point();
  const int m = nlp.num_constraints();
  std::vector<double> la(m), lb(m), lab(m), l2(m);
  for (int j = 0; j < m; ++j) {
    la[j] = std::sin(3.0 + j);
    lb[j] = std::cos(5.0 + 2.0 * j);
    lab[j] = la[j] + lb[j];
    l2[j] = 2.0 * la[j];
  }
  for (const bool with_hint : {false, true}) {
    nlp.expect_hessian_with_jacobian(with_hint);
    std::vector<double> jac(nlp.jacobian_nonzeros());
    nlp.jacobian(x.data(), jac.data());
    const size_t nh = nlp.hessian_nonzeros();
    std::vector<double> ha(nh), hb(nh), hab(nh), h2(nh);
    nlp.hessian(x.data(), 0.7, la.data(), ha.data());
    nlp.hessian(x.data(), 0.0, lb.data(), hb.data());
    nlp.hessian(x.data(), 0.7, lab.data(), hab.data());
    nlp.hessian(x.data(), 1.4, l2.data(), h2.data());
    double hmax = 0;
    for (size_t k = 0; k < nh; ++k) hmax = std::max({hmax, std::abs(ha[k]), std::abs(hb[k])});
    for (size_t k = 0; k < nh; ++k) {
      EXPECT_NEAR(hab[k], ha[k] + hb[k], 1e-12 * hmax) << "Hessian entry " << k;
      EXPECT_EQ(h2[k], 2.0 * ha[k]) << "Hessian entry " << k;
    }
  }
}

TEST_P(Derivatives, HessianIsLinearInTheMultipliers) {
  auto nlp = transcribed(GetParam(), 5);
  for (const int threads : {1, 2}) {
    nlp->threads = threads;
    expect_linear_in_multipliers(*nlp);
  }
}

TEST_P(Derivatives, ScaledAsFormedEqualScaledAfterwards) {
  auto nlp = transcribed(GetParam(), 5);
  for (const int threads : {1, 2}) {
    nlp->threads = threads;
    expect_scaled_as_formed(*nlp);
  }
}

TEST_P(Derivatives, EveryEntryIsWrittenWhateverTheArrayHeld) {
  auto nlp = transcribed(GetParam(), 5);
  for (const int threads : {1, 2}) {
    nlp->threads = threads;
    expect_every_entry_written(*nlp);
  }
}

INSTANTIATE_TEST_SUITE_P(EveryProblemAndTranscription, Derivatives, ::testing::ValuesIn(all_cases()),
                         test_name);

// The separated forms (collocation_scheme.h), studied in docs/solvers.md but not registered: their
// interpolation rows and the exact Hessian pattern, on every problem.
class SeparatedDerivatives : public ::testing::TestWithParam<Case> {};

TEST_P(SeparatedDerivatives, MatchFiniteDifferences) {
  const Case c = GetParam();
  SolveRequest req;
  req.problem = c.problem;
  const ProblemInfo info = find_problem(c.problem);
  if (!info.cases.empty()) req.case_name = info.cases.front().name;
  Problem problem = build_problem(req);
  for (int i = 0; i < problem.num_phases(); ++i) problem.phase(i).segments(2);
  CollocationScheme scheme = separated_form(
      c.transcription.rfind("gauss", 0) == 0 ? gauss_lobatto7_scheme() : hermite_simpson_scheme());
  scheme.exact_pattern = c.transcription.find("exact") != std::string::npos;
  auto nlp = LocalCollocation(scheme).transcribe(problem);
  test::expect_derivatives_match_finite_differences(*nlp, c.problem + "/" + c.transcription);
}

std::vector<Case> separated_cases() {
  std::vector<Case> r;
  for (const auto* p : problem_registry().list())
    for (const char* t : {"hermite-simpson-separated", "gauss-lobatto-7-separated-exact"})
      r.push_back({p->name, t});
  return r;
}

INSTANTIATE_TEST_SUITE_P(EveryProblem, SeparatedDerivatives, ::testing::ValuesIn(separated_cases()),
                         test_name);

}  // namespace

namespace {
// Static parameters enter the dynamics, a path constraint, a boundary function and the
// objective: their derivative entries must land on the parameter variables. With a second phase
// (linked to the first, free times) the parameters' Hessian entries exist before its segments
// add to them: those are the terms a segment adds instead of assigning (seg_hown).
TEST(DerivativesWithParameters, MatchFiniteDifferences) {
  for (const int phases : {1, 2})
    for (const int segments : {1, 2})
      for (const std::string tname : {"trapezoid", "hermite-simpson", "gauss-lobatto-7"}) {
        const auto dynamics = [](const auto* x, const auto* u, const auto* p, const auto& t, auto* dx) {
          dx[0] = x[1] * p[0] + sin(t) * p[1];
          dx[1] = u[0] * p[1] - x[0] * x[1] * p[0];
        };
        Phase ph("p", dynamics);
        ph.states({{"a", -5, 5}, {"b", -5, 5}})
            .controls({{"u", -3, 3}})
            .time(0.0, 1.5)
            .initial({0.1, 0.2})
            .path(
                "mix", [](auto x, auto u, auto p, auto) { return x[0] * u[0] * p[0] + p[1] * p[1] * x[1]; },
                -9, 9)
            .final(
                "end", [](auto x, auto, auto p) { return x[0] * p[1] + x[1] * x[1]; }, -1, 1)
            .integral_cost([](auto x, auto u, auto p, auto) { return u[0] * u[0] * p[0] + x[0] * p[1]; })
            .segments(segments);
        Problem pr;
        pr.add(ph).parameter("k", 0.1, 5, 1.3).parameter("m", -2, 2, 0.7);
        if (phases == 2) {
          Phase second("q", dynamics);
          second.states({{"a", -5, 5}, {"b", -5, 5}})
              .controls({{"u", -3, 3}})
              .initial_time(1.0, 2.0, 1.5)
              .final_time(2.5, 3.5, 3.0)
              .path(
                  "mix2", [](auto x, auto u, auto p, auto) { return x[1] * u[0] * p[1] + p[0] * x[0]; }, -9,
                  9)
              .integral_cost([](auto x, auto u, auto p, auto) { return u[0] * u[0] * p[1] * p[0] + x[1]; })
              .segments(segments);
          pr.add(second).link_continuity("p", "q");
        }
        pr.minimize(
            endpoint_objective("t", [](const auto& e) { return e.final_state(0)[1] * e.parameters()[0]; }));
        auto nlp = make_transcription(tname)->transcribe(pr);
        const int n = nlp->num_variables(), m = nlp->num_constraints();
        std::vector<double> x = nlp->initial_point();
        for (int i = 0; i < n; ++i)
          if (nlp->variable_lower()[i] != nlp->variable_upper()[i]) x[i] += 0.05 * std::sin(3.0 * i + 1);
        std::vector<double> lambda(m);
        for (int j = 0; j < m; ++j) lambda[j] = std::cos(1.0 + j);
        std::vector<double> jv(nlp->jacobian_nonzeros()), hv(nlp->hessian_nonzeros()), grad(n), gp(m), gm(m);
        nlp->jacobian(x.data(), jv.data());
        nlp->hessian(x.data(), 0.9, lambda.data(), hv.data());
        nlp->objective_gradient(x.data(), grad.data());
        std::vector<double> J(m * n, 0.0), H(n * n, 0.0);
        for (int k = 0; k < nlp->jacobian_nonzeros(); ++k)
          J[nlp->jacobian_rows()[k] * n + nlp->jacobian_cols()[k]] += jv[k];
        for (int k = 0; k < nlp->hessian_nonzeros(); ++k) {
          H[nlp->hessian_rows()[k] * n + nlp->hessian_cols()[k]] += hv[k];
          if (nlp->hessian_rows()[k] != nlp->hessian_cols()[k])
            H[nlp->hessian_cols()[k] * n + nlp->hessian_rows()[k]] += hv[k];
        }
        auto lgrad = [&](std::vector<double> xx) {
          std::vector<double> jj(nlp->jacobian_nonzeros()), gg(n);
          nlp->jacobian(xx.data(), jj.data());
          nlp->objective_gradient(xx.data(), gg.data());
          for (double& v : gg) v *= 0.9;
          for (int k = 0; k < nlp->jacobian_nonzeros(); ++k)
            gg[nlp->jacobian_cols()[k]] += lambda[nlp->jacobian_rows()[k]] * jj[k];
          return gg;
        };
        double worst = 0;
        for (int i = 0; i < n; ++i) {
          const double h = 1e-6;
          auto xp = x, xm = x;
          xp[i] += h;
          xm[i] -= h;
          nlp->constraints(xp.data(), gp.data());
          nlp->constraints(xm.data(), gm.data());
          for (int j = 0; j < m; ++j)
            worst = std::max(worst, std::abs((gp[j] - gm[j]) / (2 * h) - J[j * n + i]));
          worst = std::max(
              worst, std::abs((nlp->objective(xp.data()) - nlp->objective(xm.data())) / (2 * h) - grad[i]));
          const auto a = lgrad(xp), b = lgrad(xm);
          for (int k = 0; k < n; ++k)
            worst = std::max(worst, std::abs((a[k] - b[k]) / (2 * h) - H[k * n + i]));
        }
        EXPECT_LT(worst, 1e-6) << tname << ", " << phases << " phase(s), " << segments << " segment(s)";
        // With one segment the parameters' Hessian entries are that segment's own, assigned, and the
        // boundary function and objective add to them afterwards.
        expect_scaled_as_formed(*nlp);
        expect_every_entry_written(*nlp);
        expect_linear_in_multipliers(*nlp);
      }
}
}  // namespace

namespace {
// An endpoint objective is differentiated on the endpoint values it reads (traced once when the
// problem is transcribed), not on all of them.
TEST(EndpointObjective, IsAFunctionOfTheEndpointValuesItReads) {
  SolveRequest req;
  req.problem = "lunar-transfer";
  req.case_name = "A";
  const Problem pr = build_problem(req);
  const EndpointLayout layout = pr.endpoint_layout();
  ASSERT_EQ(layout.width, 2 * (2 * 7 + 2) + 2 * (2 * 2));  // then each phase's 2 controls at both ends
  const EndpointFunction obj = pr.objective().make(pr, layout);
  // The time of flight: the departure phase's initial time and the arrival phase's final time.
  EXPECT_EQ(obj.inputs, (std::vector<int>{7, 16 + 15}));
  ASSERT_EQ(obj.fn->inputs(), 2);
  const double z[2] = {2.0, 3.0};
  double f = 0, J[2];
  obj.fn->jacobian(z, &f, J);
  EXPECT_GT(J[1], 0.0);  // later arrival: longer
  EXPECT_LT(J[0], 0.0);  // later departure: shorter

  // The built-ins read one or two entries.
  EXPECT_EQ(total_time().make(pr, layout).inputs, (std::vector<int>{16 + 15, 7}));
  EXPECT_EQ(final_time("earth-departure").make(pr, layout).inputs, (std::vector<int>{15}));
  EXPECT_EQ(final_value("lunar-arrival", "Gamma").make(pr, layout).inputs, (std::vector<int>{16 + 8 + 6}));
}

TEST(EndpointObjective, ReadingAnotherEndpointValueLaterIsRefused) {
  Phase ph("p", [](const auto* x, const auto* u, const auto&, auto* dx) {
    dx[0] = x[1];
    dx[1] = u[0];
  });
  ph.states({{"a", -5, 5}, {"b", -5, 5}}).controls({{"u", -3, 3}}).time(0.0, 1.5).segments(2);
  Problem pr;
  pr.add(ph);
  // Traced where tf = 1 (it reads the final time only), then evaluated where it reads a state.
  pr.minimize(endpoint_objective(
      "odd", [](const auto& e) { return e.final_time(0) > 5.0 ? e.final_state(0)[0] : e.final_time(0); }));
  const EndpointFunction obj = pr.objective().make(pr, pr.endpoint_layout());
  ASSERT_EQ(obj.inputs, (std::vector<int>{5}));
  double f = 0;
  const double low = 1.0, high = 6.0;
  obj.fn->value(&low, &f);
  EXPECT_EQ(f, 1.0);
  EXPECT_THROW(obj.fn->value(&high, &f), std::logic_error);
}
}  // namespace
