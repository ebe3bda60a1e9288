#pragma once
// The Ceres options of a small solve inside a plugin's hook (a fix, an AP, a pose, a window):
// one thread, because `wisp compare` runs its runs in threads of one process and a hook's solve
// must not take more than the one it runs on; nothing logged, because a plugin speaks through
// its context's logger only.
#include <ceres/ceres.h>

namespace wisp {

inline ceres::Solver::Options quiet_solver_options(ceres::LinearSolverType linear_solver,
                                                   int max_iterations) {
  ceres::Solver::Options so;
  so.linear_solver_type = linear_solver;
  so.max_num_iterations = max_iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  return so;
}

/// Solves `problem` with quiet_solver_options(linear_solver, max_iterations); the final cost.
inline double solve_quietly(ceres::Problem& problem, ceres::LinearSolverType linear_solver,
                            int max_iterations) {
  ceres::Solver::Summary summary;
  ceres::Solve(quiet_solver_options(linear_solver, max_iterations), &problem, &summary);
  return summary.final_cost;
}

}  // namespace wisp
