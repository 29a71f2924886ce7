// The exact Jacobian, objective gradient and Hessian of the Lagrangian of a transcribed problem
// against central finite differences, at a random point near its initial guess.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "framework/nlp.h"

namespace lobatto::test {

inline void expect_derivatives_match_finite_differences(TranscribedNlp& nlp_ref, const std::string& label) {
  TranscribedNlp* nlp = &nlp_ref;
  const int n = nlp->num_variables(), m = nlp->num_constraints();

  // A random point near the initial guess, inside the bounds.
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> x = nlp->initial_point();
  for (int i = 0; i < n; ++i) {
    const double s = nlp->variable_scale_hint[i];
    double v = x[i] + 0.01 * s * u(rng);
    if (nlp->variable_lower()[i] == nlp->variable_upper()[i]) v = x[i];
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
  for (int k = 0; k < nlp->jacobian_nonzeros(); ++k)
    J[nlp->jacobian_rows()[k] * n + nlp->jacobian_cols()[k]] += jv[k];

  auto lagrangian_gradient = [&](const std::vector<double>& xx) {
    std::vector<double> jj(nlp->jacobian_nonzeros()), gg(n);
    nlp->jacobian(xx.data(), jj.data());
    nlp->objective_gradient(xx.data(), gg.data());
    for (int i = 0; i < n; ++i) gg[i] *= sigma;
    for (int k = 0; k < nlp->jacobian_nonzeros(); ++k)
      gg[nlp->jacobian_cols()[k]] += lambda[nlp->jacobian_rows()[k]] * jj[k];
    return gg;
  };
  std::vector<double> hv(nlp->hessian_nonzeros());
  nlp->hessian(x.data(), sigma, lambda.data(), hv.data());
  std::vector<double> H(static_cast<size_t>(n) * n, 0.0);
  for (int k = 0; k < nlp->hessian_nonzeros(); ++k) {
    H[nlp->hessian_rows()[k] * n + nlp->hessian_cols()[k]] += hv[k];
    if (nlp->hessian_rows()[k] != nlp->hessian_cols()[k])
      H[nlp->hessian_cols()[k] * n + nlp->hessian_rows()[k]] += hv[k];
  }

  double jerr = 0, jscale = 0, gerr = 0, gscale = 0, herr = 0, hscale = 0;
  std::vector<double> gp(m), gm(m);
  for (int i = 0; i < n; ++i) {
    // steps relative to each variable's own magnitude (Gamma is 1e-4, times are 1e3)
    const double h = 1e-6 * std::max(nlp->variable_scale_hint[i], std::abs(x[i]));
    auto xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    nlp->constraints(xp.data(), gp.data());
    nlp->constraints(xm.data(), gm.data());
    for (int j = 0; j < m; ++j) {
      const double fd = (gp[j] - gm[j]) / (2 * h);
      jerr = std::max(jerr, std::abs(fd - J[j * n + i]));
      jscale = std::max(jscale, std::abs(fd));
      // Compared as derivatives with respect to the scaled variable x_i / s_i (what the solver
      // sees): a derivative with respect to Gamma ~ 1e-4 is large, and its finite difference
      // carries the noise of the Kepler solve divided by a tiny step.
      const double s = nlp->variable_scale_hint[i];
      const double roundoff = 10 * 2.2e-16 * std::max(std::abs(gp[j]), std::abs(gm[j])) / h;
      if (s * std::abs(fd - J[j * n + i]) > 1e-6 * std::max(1.0, s * std::abs(fd)) + s * roundoff)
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
  std::printf("%s: n=%d m=%d  |dJ|=%.1e of %.1e  |dgrad|=%.1e of %.1e  |dH|=%.1e of %.1e\n", label.c_str(), n,
              m, jerr, jscale, gerr, gscale, herr, hscale);
  EXPECT_LE(jerr, 1e-6 * std::max(1.0, jscale));
  EXPECT_LE(gerr, 1e-6 * std::max(1.0, gscale));
  EXPECT_LE(herr, 1e-5 * std::max(1.0, hscale));
}

}  // namespace lobatto::test
