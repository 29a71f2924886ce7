// The scheme coefficients against ../shared/reference/collocation.md, and exactness on
// polynomials through the real NLP defects.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "driver/solve.h"
#include "framework/problem.h"
#include "transcriptions/collocation_nlp.h"
#include "transcriptions/collocation_scheme.h"

using namespace lobatto;

namespace {

TEST(GaussLobatto7, PointsAndWeights) {
  const auto s = gauss_lobatto7_scheme();
  ASSERT_EQ(s.points(), 7);
  EXPECT_NEAR(s.s[1], 0.084888051860716535, 1e-15);
  EXPECT_NEAR(s.s[2], 0.265575603264642893, 1e-15);
  EXPECT_NEAR(s.s[3], 0.5, 1e-15);
  const double w[] = {1.0 / 42,    0.138413023680782974, 0.215872690604931312,
                      128.0 / 525, 0.215872690604931312, 0.138413023680782974,
                      1.0 / 42};
  for (int k = 0; k < 7; ++k) EXPECT_NEAR(s.quadrature[k], w[k], 1e-14) << k;
  EXPECT_EQ(s.nodes, (std::vector<int>{0, 2, 4, 6}));
  EXPECT_EQ(s.colloc, (std::vector<int>{1, 3, 5}));
}

TEST(GaussLobatto7, InterpolationMatchesReference) {
  const auto s = gauss_lobatto7_scheme();
  const double A[3][4] = {{0.6186122327117854, 0.3342530959336418, 0.0152679626438848, 0.0318667087106880},
                          {0.1414452823263667, 0.3585547176736333, 0.3585547176736333, 0.1414452823263667},
                          {0.0318667087106880, 0.0152679626438848, 0.3342530959336418, 0.6186122327117854}};
  const double B[3][4] = {{0.0257387738427162, -0.0550098654524528, -0.0153026046503702, -0.0023875924396292},
                          {0.0099231760775456, 0.0962835932121974, -0.0962835932121974, -0.0099231760775456},
                          {0.0023875924396292, 0.0153026046503702, 0.0550098654524528, -0.0257387738427162}};
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(s.A(c, i), A[c][i], 1e-13) << c << "," << i;
      EXPECT_NEAR(s.B(c, i), B[c][i], 1e-13) << c << "," << i;
    }
}

TEST(GaussLobatto7, DefectsAreTheHermanConwayScaledForm) {
  // Our defect d = w (P' - h f_c) is minus the reference's Delta = w (h f_c - P').
  const auto s = gauss_lobatto7_scheme();
  const double X[3][4] = {{0.8842601093483099, -0.8236225590943267, -0.0235465327970611, -0.0370910174569221},
                          {0.0786488731947680, 0.8000760262972656, -0.8000760262972656, -0.0786488731947680},
                          {0.0370910174569221, 0.0235465327970611, 0.8236225590943267, -0.8842601093483099}};
  const double HF[3][4] = {{0.0162213410652341, 0.0971662045547157, 0.0185682012187242, 0.0027494530760009},
                           {0.0048387296682889, 0.1001382848314914, 0.1001382848314914, 0.0048387296682889},
                           {0.0027494530760009, 0.0185682012187242, 0.0971662045547157, 0.0162213410652341}};
  const double HFC[3] = {0.1384130236807830, 0.2438095238095238, 0.1384130236807830};
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(s.D(j, i), -X[j][i], 1e-13);
      EXPECT_NEAR(s.E(j, s.nodes[i]), -HF[j][i], 1e-13);
    }
    EXPECT_NEAR(s.E(j, s.colloc[j]), -HFC[j], 1e-14);
    for (int c = 0; c < 3; ++c) {
      if (c != j) {
        EXPECT_EQ(s.E(j, s.colloc[c]), 0.0);
      }
    }
  }
  // Slope table: D' = D / w.
  EXPECT_NEAR(s.D(0, 0) / s.quadrature[1], -6.3885614650514932, 1e-12);
  EXPECT_NEAR(s.E(1, 2) / s.quadrature[3], -0.4107234338791640, 1e-12);
}

TEST(GaussLobatto7, DefectsSumToTheLobattoQuadrature) {
  const auto s = gauss_lobatto7_scheme();
  // sum_j d_j = x4 - x1 - h sum_k w_k f_k
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(s.D.col(i).sum(), i == 0 ? -1.0 : i == 3 ? 1.0 : 0.0, 1e-13);
  for (int k = 0; k < 7; ++k) EXPECT_NEAR(s.E.col(k).sum(), -s.quadrature[k], 1e-13);
}

TEST(HermiteSimpson, IsSimpsonWithTheCubicMidpoint) {
  const auto s = hermite_simpson_scheme();
  EXPECT_NEAR(s.A(0, 0), 0.5, 1e-15);
  EXPECT_NEAR(s.A(0, 1), 0.5, 1e-15);
  EXPECT_NEAR(s.B(0, 0), 0.125, 1e-15);
  EXPECT_NEAR(s.B(0, 1), -0.125, 1e-15);
  EXPECT_NEAR(s.D(0, 0), -1.0, 1e-14);
  EXPECT_NEAR(s.D(0, 1), 1.0, 1e-14);
  EXPECT_NEAR(s.E(0, 0), -1.0 / 6, 1e-14);
  EXPECT_NEAR(s.E(0, 1), -4.0 / 6, 1e-14);
  EXPECT_NEAR(s.E(0, 2), -1.0 / 6, 1e-14);
}

// The separated form of Hermite-Simpson: Simpson's defect on the three states, then the cubic
// midpoint interpolant, X_m - (X_0 + X_1)/2 - h (F_0 - F_1)/8.
TEST(SeparatedForm, HermiteSimpsonIsSimpsonThenTheMidpointInterpolant) {
  const auto s = separated_form(hermite_simpson_scheme());
  EXPECT_EQ(s.name, "hermite-simpson-separated");
  ASSERT_EQ(s.nodes, (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(s.colloc.empty());
  ASSERT_EQ(s.defects(), 2);
  const double d[2][3] = {{-1, 0, 1}, {-0.5, 1, -0.5}},
               e[2][3] = {{-1.0 / 6, -4.0 / 6, -1.0 / 6}, {-0.125, 0, 0.125}};
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(s.D(j, k), d[j][k], 1e-14) << j << "," << k;
      EXPECT_NEAR(s.E(j, k), e[j][k], 1e-14) << j << "," << k;
    }
  EXPECT_EQ(s.order, 4);
  EXPECT_EQ(s.quadrature, hermite_simpson_scheme().quadrature);
  // The trapezoid has no collocation points: nothing to separate.
  EXPECT_EQ(separated_form(trapezoid_scheme()).name, "trapezoid");
}

// At a point of the compressed NLP, and the same point with the collocation states from its
// interpolant, the separated NLP has the same objective and the same values in every row the
// compressed one has (by name), and its interpolation rows vanish.
TEST(SeparatedForm, IsTheCompressedNlpWithTheCollocationStatesAsVariables) {
  for (const char* name : {"orbit-raising", "brachistochrone", "goddard-betts"})
    for (const auto& compressed_scheme : {hermite_simpson_scheme(), gauss_lobatto7_scheme()}) {
      SCOPED_TRACE(std::string(name) + " " + compressed_scheme.name);
      SolveRequest req;
      req.problem = name;
      Problem pr = build_problem(req);
      pr.phase(0).segments(4);
      CollocationNlp compressed(pr, compressed_scheme), separated(pr, separated_form(compressed_scheme));
      std::vector<double> xc = compressed.initial_point();
      for (size_t i = 0; i < xc.size(); ++i)
        xc[i] *= 1.0 + 0.01 * std::sin(3.0 * i);  // off the guess's lines
      const Trajectory tr = compressed.trajectory(xc.data());
      std::map<std::string, double> by_name;
      for (int i = 0; i < compressed.num_variables(); ++i) by_name[compressed.variable_name(i)] = xc[i];
      std::vector<double> xs(separated.num_variables());
      int from_interpolant = 0;
      for (int i = 0; i < separated.num_variables(); ++i) {
        const std::string n = separated.variable_name(i);
        if (by_name.count(n)) {
          xs[i] = by_name[n];
          continue;
        }
        const auto at = n.find(" at point "), colon = n.find(": ");
        ASSERT_NE(at, std::string::npos) << n;
        const int k = std::stoi(n.substr(at + 10));
        const std::string state = n.substr(colon + 2, at - colon - 2);
        const auto& names = tr.phases[0].state_names;
        const int r = static_cast<int>(std::find(names.begin(), names.end(), state) - names.begin());
        ASSERT_LT(r, static_cast<int>(names.size())) << n;
        xs[i] = tr.phases[0].states[k][r];
        ++from_interpolant;
      }
      EXPECT_EQ(from_interpolant,
                4 * static_cast<int>(compressed_scheme.colloc.size()) * pr.phase(0).num_states());
      EXPECT_NEAR(separated.objective(xs.data()), compressed.objective(xc.data()),
                  1e-13 * (1 + std::abs(compressed.objective(xc.data()))));
      std::vector<double> gc(compressed.num_constraints()), gs(separated.num_constraints());
      compressed.constraints(xc.data(), gc.data());
      separated.constraints(xs.data(), gs.data());
      double largest = 0;
      for (const double v : xs) largest = std::max(largest, std::abs(v));
      std::map<std::string, double> rows;
      for (int j = 0; j < compressed.num_constraints(); ++j) rows[compressed.constraint_name(j)] = gc[j];
      int shared = 0;
      for (int j = 0; j < separated.num_constraints(); ++j) {
        // A scheme of one defect a segment names it "in segment s", its separated form "in segment s.0".
        std::string row = separated.constraint_name(j);
        if (!rows.count(row) && row.size() > 2 && row.compare(row.size() - 2, 2, ".0") == 0)
          row.resize(row.size() - 2);
        const auto it = rows.find(row);
        if (it == rows.end()) {
          EXPECT_NEAR(gs[j], 0.0, 1e-14 * (1 + largest)) << separated.constraint_name(j);  // round-off of X_c
          continue;
        }
        ++shared;
        EXPECT_NEAR(gs[j], it->second, 1e-11 * (1 + std::abs(it->second))) << it->first;
      }
      EXPECT_EQ(shared, compressed.num_constraints());
      EXPECT_EQ(separated.num_constraints() - shared, from_interpolant);
    }
}

// x' = p'(t) + (x - p(t)): along x = p the defects vanish exactly when the scheme's interpolant
// reproduces p, and not otherwise.
double max_defect(const std::string& name, const CollocationScheme& scheme, int degree) {
  auto p = [degree](auto t) {
    auto v = t * 0.0 + 0.3;
    auto tk = t * 0.0 + 1.0;
    for (int k = 1; k <= degree; ++k) {
      tk = tk * t;
      v = v + tk * (0.7 / k + 0.1 * k);
    }
    return v;
  };
  auto dp = [degree](auto t) {
    auto v = t * 0.0;
    auto tk = t * 0.0 + 1.0;
    for (int k = 1; k <= degree; ++k) {
      v = v + k * (0.7 / k + 0.1 * k) * tk;
      tk = tk * t;
    }
    return v;
  };
  Phase ph("poly",
           [p, dp](const auto* x, const auto*, const auto& t, auto* dx) { dx[0] = dp(t) + (x[0] - p(t)); });
  ph.states({{"x"}}).time(0.2, 1.9).segments(3);
  Problem pr;
  pr.add(ph);
  CollocationNlp nlp(pr, scheme);
  Trajectory exact;
  PhaseTrajectory e;
  e.name = "poly";
  e.state_names = {"x"};
  for (int k = 0; k <= 400; ++k) {
    const double t = 0.2 + 1.7 * k / 400.0;
    e.time.push_back(t);
    e.states.push_back({p(t)});
    e.controls.push_back({});
  }
  exact.phases.push_back(e);
  nlp.set_initial_point(exact);
  auto x = nlp.initial_point();
  // set_initial_point interpolates linearly; put the exact values on the nodes.
  Trajectory tr = nlp.trajectory(x.data());
  std::vector<double> g(nlp.num_constraints());
  for (int i = 0; i < nlp.num_variables(); ++i) {
    const std::string n = nlp.variable_name(i);
    const auto at = n.find("at point ");
    if (at == std::string::npos) continue;
    const int k = std::stoi(n.substr(at + 9));
    x[i] = p(tr.phases[0].time[k]);
  }
  nlp.constraints(x.data(), g.data());
  double m = 0;
  for (double v : g) m = std::max(m, std::abs(v));
  (void)name;
  return m;
}

// The 3-stage Radau IIA method in closed form: c = (4 -+ sqrt 6)/10, 1 and b = (16 -+ sqrt 6)/36, 1/9.
TEST(Radau, ThreePointsAreRadauIIA) {
  const auto s = radau_scheme(3);
  ASSERT_EQ(s.points(), 4);
  EXPECT_FALSE(s.collocates_start);
  EXPECT_EQ(s.order, 5);
  const double r6 = std::sqrt(6.0);
  const double c[] = {0.0, (4 - r6) / 10, (4 + r6) / 10, 1.0};
  const double b[] = {0.0, (16 - r6) / 36, (16 + r6) / 36, 1.0 / 9};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(s.s[k], c[k], 1e-15) << k;
    EXPECT_NEAR(s.quadrature[k], b[k], 1e-15) << k;
  }
  // The differentiation rows against Radau IIA's A: with D = W (d_0 | D1), D1 X + d_0 x_0 = h F
  // for X = x_0 + h A F, so D1 A = I and D1 1 = -d_0.
  Eigen::MatrixXd D1(3, 3);
  Eigen::VectorXd d0(3);
  for (int j = 0; j < 3; ++j) {
    d0(j) = s.D(j, 0) / s.quadrature[j + 1];
    for (int i = 0; i < 3; ++i) D1(j, i) = s.D(j, i + 1) / s.quadrature[j + 1];
  }
  Eigen::MatrixXd A(3, 3);
  A << (88 - 7 * r6) / 360, (296 - 169 * r6) / 1800, (-2 + 3 * r6) / 225,  //
      (296 + 169 * r6) / 1800, (88 + 7 * r6) / 360, (-2 - 3 * r6) / 225,   //
      (16 - r6) / 36, (16 + r6) / 36, 1.0 / 9;
  EXPECT_LT((D1 * A - Eigen::MatrixXd::Identity(3, 3)).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((D1 * Eigen::VectorXd::Ones(3) + d0).cwiseAbs().maxCoeff(), 1e-13);
}

// Every degree: the points are the flipped Radau points (their interpolatory quadrature is the
// scheme's and integrates degree 2N - 2 exactly), and the start control reproduces polynomials of
// degree N - 1 through the Radau points.
TEST(Radau, WeightsAreInterpolatoryAndExactToDegree2NMinus2) {
  for (int n = 1; n <= kMaxRadauDegree; ++n) {
    const auto s = radau_scheme(n);
    const std::vector<double> radau_points(s.s.begin() + 1, s.s.end());
    const std::vector<double> w = quadrature_weights(radau_points);
    EXPECT_NEAR(s.quadrature[0], 0.0, 0.0);
    for (int j = 0; j < n; ++j) EXPECT_NEAR(s.quadrature[j + 1], w[j], 1e-13) << n << " " << j;
    for (int k = 0; k <= 2 * n - 2; ++k) {
      double q = 0;
      for (int j = 0; j <= n; ++j) q += s.quadrature[j] * std::pow(s.s[j], k);
      EXPECT_NEAR(q, 1.0 / (k + 1), 1e-13) << "degree " << n << ", monomial " << k;
    }
    if (n <= 5) {  // 2N - 1 is not integrated exactly: these are Radau's points, not Gauss's
      double q = 0;
      for (int j = 0; j <= n; ++j) q += s.quadrature[j] * std::pow(s.s[j], 2 * n - 1);
      EXPECT_GT(std::abs(q - 1.0 / (2 * n)), 1e-6) << n;
    }
    for (int k = 0; k < n; ++k) {
      double u0 = 0;
      for (int j = 1; j <= n; ++j) u0 += s.start_control[j] * std::pow(s.s[j] - 0.3, k);
      EXPECT_NEAR(u0, std::pow(-0.3, k), 1e-10) << n << " " << k;
    }
  }
}

TEST(Exactness, EachSchemeIsExactUpToItsDegree) {
  // (From degree 12 on the test polynomial's own round-off, 2.6e-12 with FMA and 6.9e-12 without,
  // comes within 30 times of the degree-(N+1) defect: the scheme is checked above for every degree.)
  for (int n : {1, 2, 4, 7, 10}) {
    const double exact = max_defect("radau", radau_scheme(n), n),
                 next = max_defect("radau", radau_scheme(n), n + 1);
    EXPECT_LT(exact, 1e-11) << n;
    EXPECT_GT(next, 30 * exact) << n;
  }
  EXPECT_LT(max_defect("trapezoid", trapezoid_scheme(), 2), 1e-13);
  EXPECT_GT(max_defect("trapezoid", trapezoid_scheme(), 3), 1e-5);
  EXPECT_LT(max_defect("hs", hermite_simpson_scheme(), 3), 1e-13);
  EXPECT_GT(max_defect("hs", hermite_simpson_scheme(), 4), 1e-5);
  EXPECT_LT(max_defect("gl7", gauss_lobatto7_scheme(), 7), 1e-12);
  EXPECT_GT(max_defect("gl7", gauss_lobatto7_scheme(), 8), 1e-8);
  EXPECT_LT(max_defect("hs separated", separated_form(hermite_simpson_scheme()), 3), 1e-13);
  EXPECT_GT(max_defect("hs separated", separated_form(hermite_simpson_scheme()), 4), 1e-5);
  EXPECT_LT(max_defect("gl7 separated", separated_form(gauss_lobatto7_scheme()), 7), 1e-12);
  EXPECT_GT(max_defect("gl7 separated", separated_form(gauss_lobatto7_scheme()), 8), 1e-8);
}

}  // namespace
