// Held by every function a back end calls back into: Ipopt's TNLP methods, NLopt's objective and
// constraints, Ceres' cost function, evaluation and iteration callbacks. It clears the upper
// halves of the vector registers (clear_upper_vector_state, solvers/solver.h) on the way out,
// whichever way the function leaves, so that the back end's SSE2 code does not pay the
// transition penalty for what our AVX-512 code left in them. (Which instruction of the scaled
// Hessian's first version escaped the compiler's own vzeroupper was not found; the guard makes
// that question moot for every evaluation.)
#pragma once

#include "solvers/solver.h"

namespace lobatto {

struct UpperVectorStateGuard {
  UpperVectorStateGuard() = default;
  UpperVectorStateGuard(const UpperVectorStateGuard&) = delete;
  UpperVectorStateGuard& operator=(const UpperVectorStateGuard&) = delete;
  ~UpperVectorStateGuard() { clear_upper_vector_state(); }
};

}  // namespace lobatto
