// Mesh refinement reaches its tolerance and the resolved optimum.
#include <gtest/gtest.h>

#include "framework/refine.h"

using namespace lobatto;

namespace {

TEST(Refine, OrbitRaisingFromACoarseMesh) {
  for (const std::string t : {"hermite-simpson", "gauss-lobatto-7"}) {
    SolveRequest r;
    r.problem = "orbit-raising";
    r.transcription = t;
    r.segments = {6};
    r.verify = false;
    r.solver_options.quiet = true;
    RefineOptions o;
    o.tolerance = 1e-7;
    const auto res = solve_refined(r, o, [&](const RefinePass& p) {
      std::printf("%s pass %d: %d segments, error %.2e, objective %.8f\n", t.c_str(), p.pass, p.segments[0],
                  p.max_error[0], p.objective);
    });
    EXPECT_TRUE(res.met) << t;
    EXPECT_GT(res.passes.size(), 1u);
    EXPECT_LE(res.passes.back().max_error[0], 1e-7);
    EXPECT_NEAR(res.outcome.objective, 1.52528, 2e-5 * 1.52528);
    double sum = 0;
    for (double f : res.mesh[0]) sum += f;
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
}

// The lunar case A from the paper's 20 + 10 mesh: the refined TOF is within 0.05% of the
// best-resolved one (33.710373 days, docs/lunar-transfer.md).
TEST(Refine, LunarFromThePapersMesh) {
  SolveRequest r;
  r.problem = "lunar-transfer";
  r.case_name = std::string("A");  // (a literal here trips GCC 12 -Wrestrict, GCC bug 105329)
  r.settings = {{"mesh_grading", "0"}};
  r.segments = {20, 10};
  r.verify = false;
  r.solver_options.quiet = true;
  RefineOptions o;
  o.tolerance = 1e-6;
  const auto res = solve_refined(r, o, [](const RefinePass& p) {
    std::printf("lunar pass %d: %d + %d segments, errors %.2e %.2e, TOF %.6f, %.2f s\n", p.pass,
                p.segments[0], p.segments[1], p.max_error[0], p.max_error[1], p.objective, p.seconds);
  });
  EXPECT_TRUE(res.met);
  EXPECT_NEAR(res.outcome.objective, 33.710373, 5e-4 * 33.710373);
}

}  // namespace
