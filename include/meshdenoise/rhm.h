// Robust and high fidelity mesh denoising (Yadav et al. 2018b): Tukey-weighted normal filtering
// interleaved with the Sun vertex step and an isotropic fairing step. docs/methods/rhm.md maps
// the paper's symbols to these fields.
//
// Scale: the radius is relative to the mean distance between centroids of edge-adjacent faces and
// the spatial sigma to each neighbourhood, so results are the same (up to the scale) on a mesh and
// on the same mesh scaled by any factor.
#pragma once

#include <string_view>
#include <vector>

#include "meshdenoise/mesh.h"
#include "meshdenoise/parameters.h"
#include "meshdenoise/progress.h"
#include "meshdenoise/stage.h"
#include "meshdenoise/topology.h"
#include "meshdenoise/unfold.h"

namespace meshdenoise {

struct RhmOptions {
  static constexpr std::string_view method = "rhm";
  static constexpr std::string_view title =
      "robust and high fidelity mesh denoising (Yadav et al. 2018b)";

  int iterations = 100;
  double radius = 2.0;
  double sigma_s = 0.35;
  double fairing = 0.2;
  double fairing_decay = 0.7;
  int vertex_iterations = 1;
  UnfoldOptions unfold;

  static const std::vector<Parameter<RhmOptions>>& parameters();
  /// Throws InvalidParameterError naming the parameter and its range.
  void validate() const;
};

inline const std::vector<Parameter<RhmOptions>>& RhmOptions::parameters() {
  using O = RhmOptions;
  static const std::vector<Parameter<O>> table = [] {
    std::vector<Parameter<O>> t{
      parameter(&O::iterations,
                {.name = "iterations",
                 .doc = "outer iterations, each a normal pass, a vertex step and a fairing step",
                 .range = closed(1, 10000)}),
      parameter(&O::radius, {.name = "radius",
                             .doc = "radius of the face neighbourhood (a disc grown over face "
                                    "adjacency)",
                             .unit = "mean distance between centroids of edge-adjacent faces",
                             .range = open_closed(0, 20)}),
      parameter(&O::sigma_s, {.name = "sigma-s", .symbol = "σ_s",
                              .doc = "width of the Tukey biweight (1 - x^2/σ_s^2)^2 on |n_i - "
                                     "n_j|, 0 beyond σ_s",
                              .range = open_closed(0, 2)}),
      parameter(&O::fairing, {.name = "fairing",
                              .doc = "initial factor of the isotropic fairing step towards the "
                                     "edge-length-weighted one-ring barycentre; 0 disables it",
                              .range = closed(0, 1)}),
      parameter(&O::fairing_decay, {.name = "fairing-decay",
                                    .doc = "multiplier of the fairing factor per outer iteration",
                                    .range = closed(0, 1)}),
      parameter(&O::vertex_iterations,
                {.name = "vertex-iterations",
                 .doc = "Sun et al. 2007 vertex steps per outer iteration",
                 .range = closed(1, 1000)}),
    };
    append_nested(t, &O::unfold, UnfoldOptions::parameters());
    return t;
  }();
  return table;
}

/// Denoised positions; residual as the progress residual of the last iteration. F consistently
/// oriented. Progress: stage "normals" once per
/// outer iteration, residual = area-weighted mean of |n'_i - n_i|^2 (change made by the normal
/// pass). Faces are never coupled across boundaries or non-manifold edges; vertices on boundary or
/// non-manifold edges are not faired. Throws InvalidParameterError.
PositionResult rhm_denoise(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                           const RhmOptions& options, const ProgressCallback& progress = {});

}  // namespace meshdenoise
