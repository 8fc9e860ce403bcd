#include "meshdenoise/select_options.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "meshdenoise/choose_options.h"
#include "meshdenoise/denoise.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/shapes.h"
#include "meshdenoise/topology.h"
#include "timer.h"

namespace meshdenoise {

void SelectOptions::validate() const { check_parameters(*this, "select"); }

namespace {

std::vector<TriMesh> patches_of(const VerticesRef& V, const FacesRef& F, const SelectOptions& o) {
  const int nf = static_cast<int>(F.rows());
  if (o.patches == 0) return {};
  if (static_cast<long long>(o.patches) * o.patch_faces >= nf)
    return {TriMesh{Vertices(V), Faces(F)}};
  const Topology topo = build_topology(F, static_cast<int>(V.rows()));
  std::vector<TriMesh> out;
  for (int p = 0; p < o.patches; ++p) {
    // Evenly spaced seed faces; a patch that stops short (a small component) is dropped.
    const int seed = static_cast<int>((2LL * p + 1) * nf / (2LL * o.patches));
    TriMesh m = connected_patch(V, F, topo, seed, o.patch_faces);
    if (2 * m.F.rows() >= o.patch_faces) out.push_back(std::move(m));
  }
  return out;
}

// Correlation across the edges of the normal-direction displacement that turned P into D (0 for
// white residuals, 1 for a smooth displacement field).
double residual_correlation(const TriMesh& P, const Vertices& D) {
  const Vectors n = vertex_normals(D, P.F);
  const Eigen::VectorXd r = ((P.V - D).array() * n.array()).rowwise().sum();
  double num = 0, den = 0;
  for (Eigen::Index f = 0; f < P.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int i = P.F(f, k), j = P.F(f, (k + 1) % 3);
      num += r(i) * r(j);
      den += 0.5 * (r(i) * r(i) + r(j) * r(j));
    }
  return den > 0 ? num / den : 0.0;
}

// RHM's candidates under SelectMethods::All: sigma-s, the width of the Tukey weight on normal
// differences, either grows with the estimated noise level (normal differences across edges grow
// with it) or sits at 1.0; above 1.0 RHM collapses (kept noise turns into features). The three
// cover RHM's grid optimum on the corpus patches within 1.02x on average (1.22x at worst), the
// two scaled-only pairs tried there within 1.07-1.18x (docs/results/auto/methods/).
struct RhmCandidate {
  const char* label;
  double sigma_s_per_level, sigma_s_lo, sigma_s_hi, radius;
};
constexpr RhmCandidate kRhmCandidates[] = {
    {"rhm", 1.75, 0.35, 1.0, 2.0},
    {"rhm-strong", 0, 1.0, 1.0, 2.0},
    {"rhm-wide", 0, 1.0, 1.0, 3.0},
};

// Every N-step solved to 1e-6 (cg_tolerance 0) in the trial; other methods as they are.
MethodOptions exact(MethodOptions x) {
  if (AsoOptions* a = std::get_if<AsoOptions>(&x)) a->cg_tolerance = 0;
  return x;
}

}  // namespace

Selection select_aso_options(const VerticesRef& V, const FacesRef& F, const MeshEstimate& e,
                             const AsoOptions& rule, const SelectOptions& o) {
  o.validate();
  rule.validate();
  validate_mesh(TriMeshRef{V, F});
  detail::Timer clock;
  Selection s;
  const AsoOptions cad = AsoOptions::preset("cad"), smooth = AsoOptions::preset("smooth");
  AsoOptions rule_sharp = rule, rule_smooth = rule;
  rule_sharp.sigma = cad.sigma;
  rule_smooth.sigma = smooth.sigma;
  auto add = [&s](const char* label, const MethodOptions& options) {
    SelectCandidate c;
    c.label = label;
    c.options = options;
    s.candidates.push_back(std::move(c));
  };
  for (const auto& [label, options] : {std::pair{"rule", rule}, {"rule-sharp", rule_sharp},
                                       {"rule-smooth", rule_smooth}, {"cad", cad},
                                       {"smooth", smooth}})
    add(label, options);
  if (o.methods == SelectMethods::All && e.samples > 0) {
    for (const RhmCandidate& r : kRhmCandidates) {
      RhmOptions x;
      x.sigma_s = std::clamp(r.sigma_s_per_level * e.noise_level, r.sigma_s_lo, r.sigma_s_hi);
      x.radius = r.radius;
      add(r.label, x);
    }
    add("bnf-global", choose_options(e, "bnf-global").options);
  }
  const std::vector<TriMesh> patches = patches_of(V, F, o);
  if (patches.empty() || e.samples == 0 || !(e.noise_level > 0)) return s;
  const double scale = 1.0 / static_cast<double>(patches.size());
  const size_t n = s.candidates.size();
  switch (o.stand_in) {
    case SelectStandIn::Rule: s.stand_ins = {0}; break;
    case SelectStandIn::RuleAndSmooth: s.stand_ins = {0, 4}; break;  // 4: preset smooth
    case SelectStandIn::Every:
      for (size_t i = 0; i < n; ++i) s.stand_ins.push_back(static_cast<int>(i));
      break;
    case SelectStandIn::Aso: s.stand_ins = {0, 1, 2, 3, 4}; break;
  }
  for (SelectCandidate& c : s.candidates) c.renoise.assign(s.stand_ins.size(), 0.0);
  // The trial solves every N-step to 1e-6 (cg_tolerance 0, exact()): candidates differ by a few
  // percent, and the inexact default moves single runs by as much (docs/methods/aso.md, "Solver
  // accuracy"); the patches are small, so this costs little. The chosen options keep the default.
  for (size_t p = 0; p < patches.size(); ++p) {
    const TriMesh& P = patches[p];
    s.faces += static_cast<int>(P.F.rows());
    std::vector<Vertices> D(n);
    for (size_t i = 0; i < n; ++i) {
      D[i] = denoise(P, exact(s.candidates[i].options)).V;
      s.candidates[i].correlation += scale * residual_correlation(P, D[i]);
    }
    NoiseOptions no;  // the same noise for every candidate
    no.level = e.noise_level;
    no.seed = static_cast<std::uint64_t>(o.seed) + p;
    for (size_t k = 0; k < s.stand_ins.size(); ++k) {
      const Vertices& D0 = D[static_cast<size_t>(s.stand_ins[k])];
      const TriMesh renoised{add_noise(D0, P.F, no), P.F};
      for (SelectCandidate& c : s.candidates)
        c.renoise[k] += scale * normal_error(denoise(renoised, exact(c.options)).V, D0, P.F).msae;
    }
  }
  s.patches = static_cast<int>(patches.size());
  // Each stand-in's scores as ratios to its best, combined by the geometric mean.
  std::vector<double> best(s.stand_ins.size(), std::numeric_limits<double>::infinity());
  for (const SelectCandidate& c : s.candidates)
    for (size_t k = 0; k < best.size(); ++k) best[k] = std::min(best[k], c.renoise[k]);
  for (SelectCandidate& c : s.candidates) {
    c.renoise_msae = c.renoise.front();
    double log_ratio = 0;
    for (size_t k = 0; k < best.size(); ++k)
      log_ratio += std::log(std::max(c.renoise[k], 1e-300) / std::max(best[k], 1e-300));
    c.score = std::exp(log_ratio / static_cast<double>(best.size()) +
                       o.correlation_weight * c.correlation);
  }
  for (size_t i = 1; i < n; ++i)
    if (s.candidates[i].score < s.candidates[static_cast<size_t>(s.chosen)].score)
      s.chosen = static_cast<int>(i);
  s.seconds = clock.seconds();
  return s;
}

}  // namespace meshdenoise
