#include "meshdenoise/tv.h"

namespace meshdenoise {

AsoOptions TvOptions::as_aso() const {
  AsoOptions o;
  o.alpha = alpha;
  o.penalty = penalty;
  o.iterations = iterations;
  o.tolerance = tolerance;
  o.solver = solver;
  o.cg_tolerance = cg_tolerance;
  o.regularizer = RegularizerOperator::Gradient;
  o.isotropic = true;
  o.fixed_weights = true;
  o.vertex = vertex;
  return o;
}

void TvOptions::validate() const { check_parameters(*this, method); }

NormalFilterResult tv_filter_normals(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                                     const TvOptions& options, const ProgressCallback& progress) {
  options.validate();
  return aso_filter_normals(V, F, topo, options.as_aso(), progress);
}

}  // namespace meshdenoise
