// L0 minimisation on vertex positions (He and Schaefer 2013), area-based edge operator.
// docs/methods/l0.md maps the paper's symbols to these fields.
//
// The method minimises |p - p*|^2 + lambda |D(p)|_0 over vertex positions p (p* the input) by
// alternating a hard threshold delta = (D p if |D p|^2 >= lambda/beta else 0) with the sparse
// solve (I + a R^T R + beta D^T D) p = p* + beta D^T delta while beta grows geometrically.
// Everything runs in units of the input's mean edge length l̄, so the result is the same (up to
// the scale) on a scaled mesh. L0 acts on positions: there is no separate vertex update.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "meshdenoise/linear_solver.h"
#include "meshdenoise/mesh.h"
#include "meshdenoise/parameters.h"
#include "meshdenoise/progress.h"
#include "meshdenoise/stage.h"
#include "meshdenoise/topology.h"
#include "meshdenoise/unfold.h"

namespace meshdenoise {

struct L0Options {
  static constexpr std::string_view method = "l0";
  static constexpr std::string_view title = "L0 minimisation (He and Schaefer 2013)";

  /// 0.02 is the paper's value; a popular public implementation uses ten times that, 0.2.
  double lambda = 0.02;
  double beta_min = 1e-3;
  double beta_max = 1e3;
  /// sqrt(2), the paper's: 40 rounds over the default beta range.
  double beta_rate = 1.4142135623730951;
  double regularizer = 0.1;
  /// D is a function of the geometry; the paper linearises it at the previous iterate, which is
  /// what the default (false) does every round.
  bool fixed_operator = false;
  /// ConjugateGradient: CG warm-started from the previous round, to relative residual
  /// cg_tolerance; a round it cannot finish within cg_max_iterations is solved by Cholesky
  /// instead. Cholesky: about ten times slower on 35K vertices. Agreement and cost:
  /// docs/methods/l0.md, "Solver and cost".
  LinearSolver solver = LinearSolver::ConjugateGradient;
  double cg_tolerance = 1e-8;
  int cg_max_iterations = 5000;
  /// Incomplete Cholesky by default: about 4x fewer CG iterations than Jacobi (docs/methods/l0.md).
  CgPreconditioner cg_preconditioner = CgPreconditioner::IncompleteCholesky;
  /// Diagnostics, not a method parameter: fill L0Report::rounds (costs energy evaluations).
  bool record_rounds = false;
  UnfoldOptions unfold;

  static const std::vector<Parameter<L0Options>>& parameters();
  /// Throws InvalidParameterError naming the parameter and its range, or beta_min >= beta_max,
  /// or more than 10000 rounds.
  void validate() const;
};

inline const std::vector<Parameter<L0Options>>& L0Options::parameters() {
  using O = L0Options;
  static const std::vector<Parameter<O>> table = [] {
    static const std::string preconditioner_doc =
        "preconditioner of the position system's CG: ichol (incomplete Cholesky, refreshed every "
        "round), jacobi (the diagonal, as earlier versions), or auto: ichol from " +
        format_number(kIncompleteCholeskyRows) + " vertices on, jacobi below";
    std::vector<Parameter<O>> t{
      parameter(&O::lambda, {.name = "lambda", .symbol = "λ",
                             .doc = "weight of |D(p)|_0; larger removes more",
                             .unit = "mean edge length^2 x mean dihedral angle (rad)",
                             .range = open_closed(0, 100)}),
      parameter(&O::beta_min, {.name = "beta-min", .symbol = "β_0", .doc = "starting beta",
                               .range = open_closed(0, 1e12)}),
      parameter(&O::beta_max, {.name = "beta-max", .symbol = "β_max",
                               .doc = "the rounds run while beta < beta-max",
                               .range = open_closed(0, 1e12)}),
      parameter(&O::beta_rate, {.name = "beta-rate", .symbol = "κ",
                                .doc = "beta multiplier per round", .range = open_closed(1, 100)}),
      parameter(&O::regularizer,
                {.name = "regularizer", .symbol = "α",
                 .doc = "weight a of the regulariser |R p|^2, halved every round; 0 disables it",
                 .unit = "mean dihedral angle (rad)", .range = closed(0, 100)}),
      parameter(&O::fixed_operator,
                {.name = "fixed-operator",
                 .doc = "compute the edge operator D once from the input instead of every round"}),
      parameter(&O::solver, {.name = "solver", .doc = "solver of the #V x #V position system"}),
      parameter(&O::cg_tolerance,
                {.name = "cg-tolerance",
                 .doc = "relative residual |b - Ap| / |b| of every coordinate's CG solve",
                 .range = closed(1e-16, 1e-3), .applies_when = "solver cg"}),
      parameter(&O::cg_max_iterations,
                {.name = "cg-max-iterations",
                 .doc = "CG iterations per coordinate and round before falling back to Cholesky",
                 .range = closed(1, 1e6), .applies_when = "solver cg"}),
      parameter(&O::cg_preconditioner,
                {.name = "cg-preconditioner", .doc = preconditioner_doc,
                 .applies_when = "solver cg"}),
    };
    for (auto* p : {&t[t.size() - 3], &t[t.size() - 2], &t.back()})
      p->applies = [](const O& o) { return o.solver == LinearSolver::ConjugateGradient; };
    append_nested(t, &O::unfold, UnfoldOptions::parameters());
    return t;
  }();
  return table;
}

/// One beta round, energies in units of l̄^2 (scale invariant).
struct L0Round {
  double beta = 0;   ///< beta of this round
  double alpha = 0;  ///< regulariser weight a of this round
  int nonzero = 0;   ///< |delta|_0: operator edges kept by the threshold
  /// E_beta(p, delta) = |p - p*|^2 + a|Rp|^2 + beta|Dp - delta|^2 + lambda |delta|_0 with this
  /// round's D, beta and a: after the threshold step (p of the previous round) and after the
  /// solve. Both steps minimise E_beta exactly, so energy_after <= energy_before.
  double energy_before = 0;
  double energy_after = 0;
  /// |p - p*|^2 + lambda #{e : |D_e p|^2 >= lambda / beta_max}: the L0 energy of this round's
  /// result, counting as nonzero what the final threshold would keep (D from the result).
  double l0_energy = 0;
  double residual = 0;        ///< RMS vertex displacement of this round's solve, in units of l̄
  int solver_iterations = 0;  ///< CG iterations, three coordinates summed (0: solved by Cholesky)
};

/// What l0_denoise found and did.
struct L0Report {
  double mean_edge_length = 0;     ///< l̄ of the input
  double mean_dihedral_angle = 0;  ///< gamma (radians) of the input over operator edges
  double lambda = 0;               ///< lambda in units of l̄^2: options.lambda x gamma
  int operator_edges = 0;  ///< rows of D: manifold-interior edges with four distinct vertices
  /// L0 energy (as L0Round::l0_energy) of the input itself.
  double initial_l0_energy = 0;
  std::vector<L0Round> rounds;  ///< only with L0Options::record_rounds
};

/// PositionResult with iterations = rounds run and residual = the last round's
/// L0Round::residual, plus the report.
struct L0Result : PositionResult {
  L0Report report;
};

/// Returns #V x 3 denoised positions. Boundary and non-manifold edges get no operator row;
/// vertices on no operator edge stay where they are. Calls progress with stage "positions" after
/// every round (residual as L0Round::residual). Throws InvalidParameterError.
L0Result l0_denoise(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                    const L0Options& options, const ProgressCallback& progress = {});

}  // namespace meshdenoise
