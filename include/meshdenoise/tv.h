// TV normal filtering (Zhang et al. 2015a): model min alpha/2 sum A|N - Nin|^2 + sum_e len(e)
// |N(t1) - N(t2)| solved by the same ALM loop as ASO with unweighted first differences.
#pragma once

#include "meshdenoise/aso.h"

namespace meshdenoise {

struct TvOptions {
  static constexpr std::string_view method = "tv";
  static constexpr std::string_view title = "TV normal filtering (Zhang et al. 2015a)";

  double alpha = 4.0;
  double penalty = 1.0;
  int iterations = 70;
  double tolerance = 1e-5;
  LinearSolver solver = LinearSolver::ConjugateGradient;
  double cg_tolerance = AsoOptions{}.cg_tolerance;
  /// The Sun-style iterative update of the TV paper's family (Sun et al. 2007), 20 iterations;
  /// VertexUpdateScheme::Zhang2018 compares it on ASO's vertex stage.
  VertexUpdateOptions vertex{VertexUpdateScheme::Sun2007, 20, 0.001};
  UnfoldOptions unfold;

  /// The fields shared with ASO are described as in AsoOptions::parameters().
  static const std::vector<Parameter<TvOptions>>& parameters();
  void validate() const;
  /// The equivalent AsoOptions (gradient operator, no weights).
  AsoOptions as_aso() const;
};

inline const std::vector<Parameter<TvOptions>>& TvOptions::parameters() {
  static const std::vector<Parameter<TvOptions>> table = [] {
    using O = TvOptions;
    auto info = [](std::string_view name) {
      for (const auto& p : AsoOptions::parameters())
        if (p.info.name == name) return p.info;
      return ParameterInfo{};
    };
    std::vector<Parameter<O>> t{
        parameter(&O::alpha, info("alpha")),         parameter(&O::penalty, info("penalty")),
        parameter(&O::iterations, info("iterations")), parameter(&O::tolerance, info("tolerance")),
        parameter(&O::solver, info("solver")),       parameter(&O::cg_tolerance, info("cg-tolerance")),
    };
    append_nested(t, &O::vertex, VertexUpdateOptions::parameters());
    append_nested(t, &O::unfold, UnfoldOptions::parameters());
    return t;
  }();
  return table;
}

/// TV normal filtering: aso_filter_normals with as_aso(). F consistently oriented.
NormalFilterResult tv_filter_normals(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                                     const TvOptions& options,
                                     const ProgressCallback& progress = {});

}  // namespace meshdenoise
