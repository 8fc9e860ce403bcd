// Vertex position update from filtered face normals (docs/methods/vertex-update.md).
#pragma once

#include <array>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "meshdenoise/enum_names.h"
#include "meshdenoise/mesh.h"
#include "meshdenoise/parameters.h"
#include "meshdenoise/progress.h"
#include "meshdenoise/stage.h"
#include "meshdenoise/topology.h"

namespace meshdenoise {

enum class VertexUpdateScheme {
  /// Zhang et al. 2018 (static/dynamic filtering): least squares over mean-centred face corners
  /// projected onto the target planes, with an orientation-neutral target for flipped faces.
  /// One factorisation for all iterations. ASO's scheme.
  Zhang2018,
  /// Sun et al. 2007: x_i += 1/|F(i)| sum_j n_j (n_j . (c_j - x_i)), Jacobi-style.
  Sun2007,
};

template <>
struct EnumNames<VertexUpdateScheme> {
  static constexpr std::array<std::string_view, 2> names{"zhang", "sun"};
};

/// Linear solver of the Zhang et al. 2018 update (its matrix is the same in every iteration).
enum class VertexSolver {
  /// ConjugateGradient from kIterativeVertexRows vertices on, Cholesky below.
  Automatic,
  /// One CHOLMOD factorisation, then exact solves.
  Cholesky,
  /// Each iteration's step from the current positions by CG with an incomplete Cholesky
  /// preconditioner (computed once), to kVertexStepReduction x its initial residual: no
  /// factorisation, the matrix's memory only.
  ConjugateGradient,
};

template <>
struct EnumNames<VertexSolver> {
  static constexpr std::array<std::string_view, 3> names{"auto", "cholesky", "cg"};
};

/// VertexSolver::Automatic's bound: the factorisation (METIS ordering, numeric factor) costs
/// more than 30 inexact CG steps from here on (docs/methods/vertex-update.md, "Solver").
inline constexpr long kIterativeVertexRows = 100000;
/// VertexSolver::ConjugateGradient stops each step's CG when its residual is this fraction of
/// the step's initial residual.
inline constexpr double kVertexStepReduction = 0.1;

struct VertexUpdateOptions {
  VertexUpdateScheme scheme = VertexUpdateScheme::Zhang2018;
  int iterations = 30;
  double fidelity = 0.001;
  VertexSolver solver = VertexSolver::Automatic;

  static const std::vector<Parameter<VertexUpdateOptions>>& parameters();
  /// Throws InvalidParameterError naming the parameter and its range.
  void validate() const;
};

inline const std::vector<Parameter<VertexUpdateOptions>>& VertexUpdateOptions::parameters() {
  using O = VertexUpdateOptions;
  static const std::vector<Parameter<O>> table = [] {
    // Built from the constants, so the numbers are written once.
    static const std::string solver_doc =
        "linear solver of the zhang update: cholesky (one factorisation, exact solves), cg (each "
        "step by incomplete-Cholesky CG to " + format_number(kVertexStepReduction) +
        " x its initial residual: no factorisation, about 3x faster at 1M faces, MSAE within "
        "0.1%), or auto: cg from " + format_number(kIterativeVertexRows) +
        " vertices, cholesky below";
    std::vector<Parameter<O>> t{
        parameter(&O::scheme, {.name = "vertex-update",
                               .doc = "vertex update: zhang (Zhang et al. 2018) or sun (Sun et al. "
                                      "2007)"}),
        parameter(&O::iterations, {.name = "vertex-iterations", .symbol = "N",
                                   .doc = "vertex update iterations", .range = closed(1, 10000)}),
        parameter(&O::fidelity,
                  {.name = "vertex-fidelity",
                   .doc = "weight w of |X - X0|^2, w = fidelity x #F/#V; 0 leaves translation "
                          "free (regularised internally)",
                   .range = closed(0, 1e6),  // beyond, w #F/#V overflows the system
                   .applies_when = "vertex-update zhang"}),
        parameter(&O::solver,
                  {.name = "vertex-solver",
                   .doc = solver_doc,
                   .applies_when = "vertex-update zhang"}),
    };
    for (size_t i = t.size() - 2; i < t.size(); ++i)
      t[i].applies = [](const O& o) { return o.scheme == VertexUpdateScheme::Zhang2018; };
    return t;
  }();
  return table;
}

/// Moves V0 so that the faces' normals approach target_normals (#F x 3, unit). Residual (and
/// progress): RMS over faces of |n_f - target_f|. Faces whose target is zero keep their current
/// shape (Zhang2018) or exert no pull (Sun2007).
/// Throws InvalidParameterError, also for a target that is not finite or neither zero nor unit
/// (within 1e-3); InvalidMeshError for an invalid mesh (validate_mesh).
PositionResult update_vertices(const VerticesRef& V0, const FacesRef& F, const Topology& topo,
                               const Vectors& target_normals, const VertexUpdateOptions& options,
                               const ProgressCallback& progress = {});

}  // namespace meshdenoise
