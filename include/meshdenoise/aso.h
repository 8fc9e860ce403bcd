// ASO: anisotropic second-order normal filtering (Liu et al., CAGD 2019), model (3) solved by
// Algorithm 1 (variable splitting + augmented Lagrangian, dynamic weights), followed by the vertex
// update of Zhang et al. 2018. docs/methods/aso.md maps the paper's symbols to these fields.
//
// Scale: the filter runs on the mesh scaled to unit mean edge length, so alpha, sigma and the
// penalty mean the same on a mesh and on the same mesh scaled by any factor, and at any
// resolution. The paper's alpha (mesh scaled to unit bounding-box diagonal) is
// alpha_paper = alpha * diagonal / mean_edge_length; see alpha_bbox_equivalent().
#pragma once

#include <array>
#include <string_view>
#include <vector>

#include "meshdenoise/linear_solver.h"
#include "meshdenoise/mesh.h"
#include "meshdenoise/operators.h"
#include "meshdenoise/parameters.h"
#include "meshdenoise/progress.h"
#include "meshdenoise/stage.h"
#include "meshdenoise/topology.h"
#include "meshdenoise/unfold.h"
#include "meshdenoise/vertex_update.h"

namespace meshdenoise {

/// The norm of ASO's regularisation term.
enum class RegularizerNorm {
  /// sum_l len(l) |D(N)_l|, model (3) of the paper: piecewise-smooth normals with sharp creases.
  L1,
  /// sum_l len(l) |D(N)_l|^2 / 2 (an extension): a low-pass of the normal field, which keeps no
  /// crease but does not flatten curved regions into facets as the L1 term does on organic
  /// shapes; its alpha is a quarter or less of the L1 model's for the same smoothing.
  Quadratic,
  /// sum_l len(l) H_δ(|D(N)_l|) (an extension), Huber's norm: |t|^2 / 2δ below δ, |t| - δ/2
  /// above; quadratic where the normals vary smoothly (no facets), L1 across creases (kept sharp).
  /// δ -> 0 is the L1 model; with δ above every |D(N)| it is the quadratic norm at alpha x δ.
  Huber,
};

template <>
struct EnumNames<RegularizerNorm> {
  static constexpr std::array<std::string_view, 3> names{"l1", "quadratic", "huber"};
};

struct AsoOptions {
  static constexpr std::string_view method = "aso";
  static constexpr std::string_view title =
      "ASO: anisotropic second-order normal filtering (Liu et al. 2019)";

  // Defaults are preset "cad"; the meaning, range and unit of each field are in parameters().
  double alpha = 4.0;
  double sigma = 0.7;
  double penalty = 1.0;
  int iterations = 70;
  double tolerance = 1e-5;
  int stall_window = 0;
  bool fixed_weights = false;
  bool isotropic = false;
  bool guided_weights = false;
  double guide_sigma = 0.3;
  RegularizerOperator regularizer = RegularizerOperator::SecondOrder;
  RegularizerNorm norm = RegularizerNorm::L1;
  double huber_delta = 0.1;
  LinearSolver solver = LinearSolver::ConjugateGradient;
  double cg_tolerance = 0.01;
  CgPreconditioner cg_preconditioner = CgPreconditioner::Automatic;
  VertexUpdateOptions vertex;  ///< Zhang et al. 2018, 30 iterations
  UnfoldOptions unfold;        ///< off: the paper's method

  /// The relative residual at which each CG solve of the normal step stops lies in
  /// [kCgFloor, kCgCeiling] (cg_tolerance says where).
  static constexpr double kCgFloor = 1e-6, kCgCeiling = 1e-3;

  static const std::vector<Parameter<AsoOptions>>& parameters();
  /// Named starting points: "cad" (sharp features, the default) and "smooth" (organic shapes,
  /// scans). docs/methods/aso.md says how they were chosen.
  static const std::vector<Preset<AsoOptions>>& presets();
  /// presets() by name. Throws InvalidParameterError for an unknown name.
  static AsoOptions preset(std::string_view name);
  /// Throws InvalidParameterError naming the parameter and its range.
  void validate() const;
};

inline const std::vector<Parameter<AsoOptions>>& AsoOptions::parameters() {
  static const std::vector<Parameter<AsoOptions>> table = [] {
    // Built from the constants, so the numbers are written once.
    static const std::string cg_doc =
        "c: each CG solve of the normal step stops at relative residual c x the RMS change of "
        "the normals in the previous iteration, within [" + format_number(kCgFloor) + ", " +
        format_number(kCgCeiling) + "] (" + format_number(kCgFloor) + " for the first); 0 solves "
        "every step to " + format_number(kCgFloor) + "; only with solver cg";
    static const std::string preconditioner_doc =
        "preconditioner of the normal step's CG: ichol (incomplete Cholesky: about 4x fewer "
        "iterations, each about twice the memory traffic), jacobi (the diagonal, as earlier "
        "versions), or auto: ichol from " + format_number(kIncompleteCholeskyRows) +
        " faces on, jacobi below; only with solver cg";
    using O = AsoOptions;
    Parameter<O> huber_delta = parameter(
        &O::huber_delta,
        {.name = "huber-delta", .symbol = "δ",
         .doc = "where Huber's norm turns from quadratic to L1, in |D(N)| (weighted second "
                "differences of unit normals)",
         .range = open_closed(0, 1e3), .applies_when = "norm huber"});
    huber_delta.applies = [](const O& o) { return o.norm == RegularizerNorm::Huber; };
    std::vector<Parameter<O>> t{
        parameter(&O::alpha, {.name = "alpha", .symbol = "α",
                              .doc = "fidelity weight of model (3); larger keeps more of the input",
                              .unit = "at unit mean edge length", .range = open_closed(0, 1e8)}),
        parameter(&O::sigma, {.name = "sigma", .symbol = "σ",
                              .doc = "width of the edge weight exp(-|n1-n2|^2/2σ^2); small keeps "
                                     "features (and noise), large smooths isotropically",
                              .range = open_closed(0, 1e3)}),
        parameter(&O::penalty, {.name = "penalty", .symbol = "r",
                                .doc = "ALM penalty (not given by the paper)",
                                .range = open_closed(0, 1e6)}),
        parameter(&O::iterations, {.name = "iterations", .symbol = "K",
                                   .doc = "maximum ALM iterations", .range = closed(1, 100000)}),
        parameter(&O::tolerance,
                  {.name = "tolerance", .symbol = "ε",
                   .doc = "stop when the area-weighted mean squared normal change is below this",
                   .range = closed_open(0, 1)}),
        parameter(&O::stall_window,
                  {.name = "stall-window", .symbol = "W",
                   .doc = "also stop when the smallest change of the last W iterations is not "
                          "10% below the smallest of the W before: the dynamic weights can keep "
                          "the change on a plateau above the tolerance (an extension, on in "
                          "preset smooth; 0: the paper's rule only)",
                   .range = closed(0, 100000)}),
        parameter(&O::fixed_weights,
                  {.name = "fixed-weights",
                   .doc = "weights from the input normals only, no dynamic re-weighting (the "
                          "paper's Fig. 2 ablation)"}),
        parameter(&O::guided_weights,
                  {.name = "guided-weights",
                   .doc = "edge weights from a guide normal per face, a robust mean over the "
                          "faces sharing a vertex with it, instead of its own normal: an extension "
                          "against noise kept as features and flipped faces "
                          "(docs/methods/aso.md)"}),
        parameter(&O::guide_sigma,
                  {.name = "guide-sigma", .symbol = "h",
                   .doc = "width of the guide's kernel: the area-weighted vertex-ring mean m_t, "
                          "then the same mean weighted by exp(-|m_t-n_s|^2/2h^2); large h keeps the "
                          "plain mean (more robust, rounder edges); only with guided-weights",
                   .range = open_closed(0, 1e3)}),
        parameter(&O::isotropic, {.name = "isotropic",
                                  .doc = "unweighted operator (w = 1 everywhere) instead of the "
                                         "anisotropic one"}),
        parameter(&O::regularizer,
                  {.name = "operator",
                   .doc = "regulariser: ASO's second-order operator, or the section 4.3 "
                          "ablations"}),
        parameter(&O::norm,
                  {.name = "norm",
                   .doc = "norm of the regularisation term: l1 (the paper's model 3, keeps sharp "
                          "features) or quadratic (an extension for smooth organic shapes: a "
                          "low-pass of the normals without the L1 term's facets; alpha 0.5-2) "
                          "or huber (quadratic below huber-delta, L1 above: both in one model)"}),
        huber_delta,
        parameter(&O::solver, {.name = "solver", .doc = "linear solver of the normal step"}),
        parameter(&O::cg_tolerance, {.name = "cg-tolerance", .doc = cg_doc, .range = closed(0, 1)}),
        parameter(&O::cg_preconditioner, {.name = "cg-preconditioner", .doc = preconditioner_doc}),
    };
    append_nested(t, &O::vertex, VertexUpdateOptions::parameters());
    append_nested(t, &O::unfold, UnfoldOptions::parameters());
    return t;
  }();
  return table;
}

/// Filters the face normals of (V, F) by the L1 model with the chosen operator and ALM.
/// F must be consistently oriented (see orient_consistently). Throws InvalidParameterError.
NormalFilterResult aso_filter_normals(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                                      const AsoOptions& options,
                                      const ProgressCallback& progress = {});

/// The paper's alpha (unit bounding-box diagonal) equivalent to alpha at unit mean edge length,
/// measured as denoise() runs: without the faces at far vertices (near_part, parts.h).
double alpha_bbox_equivalent(double alpha, const VerticesRef& V, const FacesRef& F);

}  // namespace meshdenoise
