// Exact Jacobian, objective gradient and Hessian of the Lagrangian against central finite
// differences, for every registered problem and every transcription. Grows automatically as
// problems are registered.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "framework/registry.h"
#include "framework/solve.h"

using namespace lobatto;

namespace {

struct Case {
  std::string problem, transcription;
};

std::vector<Case> all_cases() {
  std::vector<Case> r;
  for (const auto* p : problem_registry().list())
    for (const auto* t : transcription_registry().list()) r.push_back({p->name, t->name});
  return r;
}

class Derivatives : public ::testing::TestWithParam<Case> {};

TEST_P(Derivatives, MatchFiniteDifferences) {
  const Case c = GetParam();
  SolveRequest req;
  req.problem = c.problem;
  const ProblemInfo info = find_problem(c.problem);
  if (!info.cases.empty()) req.case_name = info.cases.front().name;
  Problem problem = build_problem(req);
  for (int i = 0; i < problem.num_phases(); ++i) problem.phase(i).segments(2);
  auto nlp = make_transcription(c.transcription)->transcribe(problem);
  const int n = nlp->num_variables(), m = nlp->num_constraints();

  // A random point near the initial guess, inside the bounds.
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> x = nlp->initial_point();
  for (int i = 0; i < n; ++i) {
    const double s = nlp->variable_scale_hint[i];
    double v = x[i] + 0.01 * s * u(rng);
    if (nlp->x_lower[i] == nlp->x_upper[i]) v = x[i];
    x[i] = v;
  }
  std::vector<double> lambda(m);
  for (double& l : lambda) l = u(rng);
  const double sigma = 0.7;

  // Dense exact Jacobian and gradient.
  std::vector<double> jv(nlp->jacobian_nonzeros()), grad(n);
  nlp->jacobian(x.data(), jv.data());
  nlp->objective_gradient(x.data(), grad.data());
  std::vector<double> J(static_cast<size_t>(m) * n, 0.0);
  for (int k = 0; k < nlp->jacobian_nonzeros(); ++k) J[nlp->jac_rows[k] * n + nlp->jac_cols[k]] += jv[k];

  auto lagrangian_gradient = [&](const std::vector<double>& xx) {
    std::vector<double> jj(nlp->jacobian_nonzeros()), gg(n);
    nlp->jacobian(xx.data(), jj.data());
    nlp->objective_gradient(xx.data(), gg.data());
    for (int i = 0; i < n; ++i) gg[i] *= sigma;
    for (int k = 0; k < nlp->jacobian_nonzeros(); ++k) gg[nlp->jac_cols[k]] += lambda[nlp->jac_rows[k]] * jj[k];
    return gg;
  };
  std::vector<double> hv(nlp->hessian_nonzeros());
  nlp->hessian(x.data(), sigma, lambda.data(), hv.data());
  std::vector<double> H(static_cast<size_t>(n) * n, 0.0);
  for (int k = 0; k < nlp->hessian_nonzeros(); ++k) {
    H[nlp->hess_rows[k] * n + nlp->hess_cols[k]] += hv[k];
    if (nlp->hess_rows[k] != nlp->hess_cols[k]) H[nlp->hess_cols[k] * n + nlp->hess_rows[k]] += hv[k];
  }

  double jerr = 0, jscale = 0, gerr = 0, gscale = 0, herr = 0, hscale = 0;
  std::vector<double> gp(m), gm(m);
  for (int i = 0; i < n; ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[i]));
    auto xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    nlp->constraints(xp.data(), gp.data());
    nlp->constraints(xm.data(), gm.data());
    for (int j = 0; j < m; ++j) {
      const double fd = (gp[j] - gm[j]) / (2 * h);
      jerr = std::max(jerr, std::abs(fd - J[j * n + i]));
      jscale = std::max(jscale, std::abs(fd));
      if (std::abs(fd - J[j * n + i]) > 1e-6 * std::max(1.0, std::abs(fd)))
        ADD_FAILURE() << "Jacobian d(" << nlp->constraint_name(j) << ")/d(" << nlp->variable_name(i)
                      << "): exact " << J[j * n + i] << ", finite difference " << fd;
    }
    const double fdg = (nlp->objective(xp.data()) - nlp->objective(xm.data())) / (2 * h);
    gerr = std::max(gerr, std::abs(fdg - grad[i]));
    gscale = std::max(gscale, std::abs(fdg));
    const auto lp = lagrangian_gradient(xp), lm = lagrangian_gradient(xm);
    for (int k = 0; k < n; ++k) {
      const double fd = (lp[k] - lm[k]) / (2 * h);
      herr = std::max(herr, std::abs(fd - H[k * n + i]));
      hscale = std::max(hscale, std::abs(fd));
    }
  }
  std::printf("%s/%s: n=%d m=%d  |dJ|=%.1e of %.1e  |dgrad|=%.1e of %.1e  |dH|=%.1e of %.1e\n", c.problem.c_str(),
              c.transcription.c_str(), n, m, jerr, jscale, gerr, gscale, herr, hscale);
  EXPECT_LE(jerr, 1e-6 * std::max(1.0, jscale));
  EXPECT_LE(gerr, 1e-6 * std::max(1.0, gscale));
  EXPECT_LE(herr, 1e-5 * std::max(1.0, hscale));
}

INSTANTIATE_TEST_SUITE_P(EveryProblemAndTranscription, Derivatives, ::testing::ValuesIn(all_cases()),
                         [](const auto& info) {
                           std::string s = info.param.problem + "_" + info.param.transcription;
                           for (char& ch : s)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });

}  // namespace
