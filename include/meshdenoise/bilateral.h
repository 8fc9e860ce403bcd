// Bilateral normal filtering (Zheng et al. 2011), local and global variants.
// docs/methods/bnf-local.md and bnf-global.md map the paper's symbols to these fields.
//
// Scale: sigma_c is a multiple of the mean distance between centroids of edge-adjacent faces and
// the area weights cancel in the normalisations, so results are the same (up to the scale) on a
// mesh and on the same mesh scaled by any factor.
#pragma once

#include <string_view>
#include <vector>

#include "meshdenoise/mesh.h"
#include "meshdenoise/parameters.h"
#include "meshdenoise/progress.h"
#include "meshdenoise/stage.h"
#include "meshdenoise/topology.h"
#include "meshdenoise/unfold.h"
#include "meshdenoise/vertex_update.h"

namespace meshdenoise {

struct BnfLocalOptions {
  static constexpr std::string_view method = "bnf-local";
  static constexpr std::string_view title = "local bilateral normal filtering (Zheng et al. 2011)";

  double sigma_c = 1.0;
  double sigma_s = 0.35;
  int iterations = 20;
  /// The paper's own vertex stage: Sun et al. 2007, 10 iterations.
  VertexUpdateOptions vertex{VertexUpdateScheme::Sun2007, 10, 0.001};
  UnfoldOptions unfold;

  static const std::vector<Parameter<BnfLocalOptions>>& parameters();
  /// Throws InvalidParameterError naming the parameter and its range.
  void validate() const;
};

struct BnfGlobalOptions {
  static constexpr std::string_view method = "bnf-global";
  static constexpr std::string_view title = "global bilateral normal filtering (Zheng et al. 2011)";

  /// 0.01 ("about 0.01" in the literature) left fandisk-0.3 at 4.4x less error, 0.003 gives 7.3x
  /// and still keeps a clean cube's edges within 1e-3 rad.
  double lambda = 0.003;
  double sigma_c = 1.0;
  double sigma_s = 0.35;
  /// The paper's own vertex stage: Sun et al. 2007, 10 iterations.
  VertexUpdateOptions vertex{VertexUpdateScheme::Sun2007, 10, 0.001};
  UnfoldOptions unfold;

  static const std::vector<Parameter<BnfGlobalOptions>>& parameters();
  /// Throws InvalidParameterError naming the parameter and its range.
  void validate() const;
};

namespace detail {
inline ParameterInfo bnf_sigma_c() {
  return {.name = "sigma-c", .symbol = "σ_c",
          .doc = "width of the Gaussian on centroid distances |c_i - c_j|",
          .unit = "mean distance between centroids of edge-adjacent faces",
          .range = open_closed(0, 100)};
}
inline ParameterInfo bnf_sigma_s() {
  return {.name = "sigma-s", .symbol = "σ_s",
          .doc = "width of the Gaussian on normal differences |n_i - n_j|",
          .range = open_closed(0, 10)};
}
}  // namespace detail

inline const std::vector<Parameter<BnfLocalOptions>>& BnfLocalOptions::parameters() {
  static const std::vector<Parameter<BnfLocalOptions>> table = [] {
    using O = BnfLocalOptions;
    std::vector<Parameter<O>> t{
        parameter(&O::sigma_c, detail::bnf_sigma_c()),
        parameter(&O::sigma_s, detail::bnf_sigma_s()),
        parameter(&O::iterations, {.name = "iterations", .symbol = "n_iter",
                                   .doc = "normal filtering passes", .range = closed(1, 10000)}),
    };
    append_nested(t, &O::vertex, VertexUpdateOptions::parameters());
    append_nested(t, &O::unfold, UnfoldOptions::parameters());
    return t;
  }();
  return table;
}

inline const std::vector<Parameter<BnfGlobalOptions>>& BnfGlobalOptions::parameters() {
  static const std::vector<Parameter<BnfGlobalOptions>> table = [] {
    using O = BnfGlobalOptions;
    std::vector<Parameter<O>> t{
        parameter(&O::lambda,
                  {.name = "lambda", .symbol = "λ",
                   .doc = "fidelity weight of (1 - λ) Σ A_i |n_i - Σ W_ij n_j|^2 + λ Σ A_i |n_i - "
                          "n0_i|^2",
                   .range = open(0, 1)}),
        parameter(&O::sigma_c, detail::bnf_sigma_c()),
        parameter(&O::sigma_s, detail::bnf_sigma_s()),
    };
    append_nested(t, &O::vertex, VertexUpdateOptions::parameters());
    append_nested(t, &O::unfold, UnfoldOptions::parameters());
    return t;
  }();
  return table;
}

/// Local bilateral normal filtering. F consistently oriented. Progress: stage "normals" after
/// every iteration, residual = area-weighted mean of |n_i^t - n_i^(t-1)|^2 (also the result's
/// residual). Degenerate (zero-area) faces carry no weight; they receive the weighted average of
/// their neighbours (zero only when that is zero too).
NormalFilterResult bnf_local_filter_normals(const VerticesRef& V, const FacesRef& F,
                                            const Topology& topo, const BnfLocalOptions& options,
                                            const ProgressCallback& progress = {});

/// Global bilateral normal filtering: one sparse SPD solve (Jacobi-preconditioned conjugate
/// gradients on the three columns at once), then rows normalised. Progress: stage "normals" per
/// CG iteration with the relative residual |b - Mx| / |b|; the result has iterations 1 and that
/// residual at the end.
NormalFilterResult bnf_global_filter_normals(const VerticesRef& V, const FacesRef& F,
                                             const Topology& topo, const BnfGlobalOptions& options,
                                             const ProgressCallback& progress = {});

}  // namespace meshdenoise
