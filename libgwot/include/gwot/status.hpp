// Outcome of a solver run, shared by every solver of libgwot.
#pragma once

#include <string_view>

namespace gwot {

/// What a solver achieved. Solvers never print: a run that did not converge says so here.
enum class Status {
  Converged,         ///< Iterative solver met its stopping rule.
  MaxIterations,     ///< Iteration budget exhausted before the stopping rule was met.
  NumericalFailure,  ///< Non-finite values appeared; the result holds the last finite iterate.
  Optimal,           ///< Exact solver found a proven optimum.
  Infeasible,        ///< The problem has no feasible solution (e.g. forbidden entries).
};

/// Short lower-case name of a status ("converged", "max_iterations", ...).
constexpr std::string_view to_string(Status s) noexcept {
  switch (s) {
    case Status::Converged: return "converged";
    case Status::MaxIterations: return "max_iterations";
    case Status::NumericalFailure: return "numerical_failure";
    case Status::Optimal: return "optimal";
    case Status::Infeasible: return "infeasible";
  }
  return "unknown";
}

/// True when the solution in a result can be used as an answer to the problem posed.
constexpr bool is_success(Status s) noexcept {
  return s == Status::Converged || s == Status::Optimal;
}

}  // namespace gwot
