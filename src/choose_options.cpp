#include "meshdenoise/choose_options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <variant>

#include "meshdenoise/errors.h"
#include "meshdenoise/parts.h"
#include "rhm_candidates.h"
#include "tangential_noise.h"

namespace meshdenoise {
namespace {

// One fitted parameter of one method:
//   value = clamp(exp(c0 + cx x + cf f + cxf x f), lo, hi),
//   x = log(max(noise_level, kNoiseFloor)), f = feature_score
// [lo, hi] is the range of the corpus grid, so the rule never extrapolates; integer parameters
// are rounded.
struct Rule {
  std::string_view method, parameter;
  double c0, cx, cf, cxf, lo, hi;
};

// Below this the estimate cannot tell noise from fine detail (docs/methods/estimate.md).
constexpr double kNoiseFloor = 0.02;

// Share of outliers (MeshEstimate::outlier_share) from which the input reads as impulsive: at
// most 1.5e-4 on the Gaussian held-out inputs, 0.0003-0.035 at 10-30 % impulsive noise of level
// 0.5-1 on the shared meshes (under 1e-3 only where noise_level already reads the RMS); clean
// meshes reach more (misfit at creases) with RMS levels under 0.07.
constexpr double kImpulsiveShare = 1e-3;
// At most this x noise_level: a few huge spikes on Gaussian noise (1 % at 10 edge lengths) would
// otherwise read as a level of 1 and more; 10-30 % impulsive noise reads 1.0-1.8 x.
constexpr double kImpulsiveCap = 2.0;

// The auto preset's coefficients: written here and nowhere else (docs/methods/auto.md shows
// them by running the rule, never by copying them).
// - aso: `bash scripts/fit-auto.sh` (corpus docs/results/auto/corpus/corpus-aso.csv: 12 clean
//   meshes, patches and generated shapes, 8 noise settings, 6 x 4 alpha/sigma grid; fit log and
//   leave-one-mesh-out table in fit.md there).
// - l0, bnf-local, bnf-global: `bash scripts/fit-auto-methods.sh` (corpus-methods.csv there; log
//   in methods-fit.md).
// rhm follows detail::kRhmByLevel (rhm_candidates.h), and from the method level's noise floor
// RHM's settings of the method level ranked by the trial. Methods or parameters not listed (tv,
// every other field) keep their defaults.
constexpr Rule kRules[] = {
    // method, parameter, c0, cx, cf, cxf, lo, hi
    {"aso", "alpha", 0.3335, -0.7446, 0.8100, 0, 3, 34},
    {"aso", "sigma", 0.7164, 0.5040, -0.0142, 0, 0.5, 3},
    {"l0", "lambda", 1.9524, 2.9367, 0, 0, 0.05, 1.6},
    {"bnf-local", "sigma-s", -0.7975, 0.0009, 0, 0, 0.2, 0.9},
    {"bnf-local", "iterations", 2.9964, 0.0013, 0, 0, 5, 20},
    {"bnf-global", "lambda", -10.4320, -0.5201, 0, 0, 0.003, 0.03},
    {"bnf-global", "sigma-s", -0.1345, 0.3992, 0, 0, 0.2, 0.7},
};

// `--method M` under auto for the methods listed: the trial on patches ranks M's settings on
// this grid (every pair of the two parameters' values) by the re-noise score against ASO's five
// results (select_method_settings), as it ranks RHM's for `--method rhm`; kRules then stands
// only where no trial runs. The grid is that of the method's corpus (scripts/fit-auto-methods.sh),
// where the best setting depends on the mesh more than the estimates tell: bnf-local's rule came
// within 1.44x of each corpus input's best on average. On 20 held-out inputs (docs/methods/auto.md,
// "The other methods") the trial is 1.01x the grid's best there against the rule's 1.23x. TV
// has no rule (its defaults, alpha 4): the trial ranks alpha 1-16, 0.60x the MSAE of TV auto
// before on the same inputs (docs/methods/auto.md).
// bnf-global is not listed: its trial (lambda 0.003-0.1 x sigma-s 0.2-1) gained only 0.98x on
// the same inputs (7 worse by 5 %, 6 better) for 3 s of trial on bunny-0.2, so its rule stays.
struct TrialGrid {
  std::string_view method, a;
  std::span<const double> a_values;
  std::string_view b;
  std::span<const double> b_values;
};
constexpr double kBnfLocalSigmaS[] = {0.2, 0.3, 0.45, 0.65, 0.9};
constexpr double kBnfLocalIterations[] = {5, 10, 20, 40};
constexpr double kTvAlpha[] = {1, 2, 4, 8, 16};
constexpr double kTvIterations[] = {70};  // TV's default: alpha alone is ranked
constexpr TrialGrid kTrialGrids[] = {
    {"bnf-local", "sigma-s", kBnfLocalSigmaS, "iterations", kBnfLocalIterations},
    {"tv", "alpha", kTvAlpha, "iterations", kTvIterations},
};

const TrialGrid* trial_grid(std::string_view method) {
  for (const TrialGrid& g : kTrialGrids)
    if (g.method == method) return &g;
  return nullptr;
}

double evaluate(const Rule& r, const MeshEstimate& e) {
  const double x = std::log(std::max(e.noise_level, kNoiseFloor));
  const double f = e.feature_score;
  return std::clamp(std::exp(r.c0 + r.cx * x + r.cf * f + r.cxf * x * f), r.lo, r.hi);
}

std::string percent(double share) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f %% of the faces", 100 * share);
  return buf;
}

// The main parameters of a trial candidate, for the reason line.
std::string describe(const MethodOptions& options) {
  char buf[192];
  if (const auto* a = std::get_if<AsoOptions>(&options))
    std::snprintf(buf, sizeof buf, "alpha %.3g, sigma %.3g%s%s", a->alpha, a->sigma,
                  a->norm == RegularizerNorm::L1 ? "" : (", norm " + std::string(enum_name(a->norm))).c_str(),
                  a->regularizer == RegularizerOperator::SecondOrder
                      ? ""
                      : (", operator " + std::string(enum_name(a->regularizer))).c_str());
  else if (const auto* r = std::get_if<RhmOptions>(&options))
    std::snprintf(buf, sizeof buf, "rhm: sigma-s %.3g, radius %.3g", r->sigma_s, r->radius);
  else if (const auto* g = std::get_if<BnfGlobalOptions>(&options)) {
    // The vertex stage too where it is not the method's own (auto's bnf-global runs ASO's), so
    // that the line, given as flags, runs the same options (lambda and sigma-s to 3 digits).
    std::string vertex;
    const VertexUpdateOptions own = BnfGlobalOptions{}.vertex;
    for (const auto& p : VertexUpdateOptions::parameters())
      if (p.get(g->vertex) != p.get(own))
        vertex += ", " + std::string(p.info.name) + " " + format_value(p.get(g->vertex));
    std::snprintf(buf, sizeof buf, "bnf-global: lambda %.3g, sigma-s %.3g%s", g->lambda,
                  g->sigma_s, vertex.c_str());
  } else
    std::snprintf(buf, sizeof buf, "%s", std::string(method_name(options)).c_str());
  return buf;
}

// Auto repairs folds (docs/methods/unfold.md, "Auto's mode"): where the noise reads tangential,
// the input's before the method and the result's after it (`both`); elsewhere only those the
// method made (`new`), since folds of an input with noise along the normals are mostly the
// surface's own (thin features, a decimator's fold-overs). The trial on patches runs the
// candidates without it, so the choice is that of the methods as published.
AutoChoice with_fold_repair(AutoChoice c) {
  const UnfoldMode mode = reads_tangential_noise(c.estimate) ? UnfoldMode::Both : UnfoldMode::New;
  unfold_options(c.options).mode = mode;
  c.reason += "; unfold " + std::string(enum_name(mode));
  return c;
}

// Tangential noise (reads_tangential_noise): a longer vertex stage (tangential_noise.h).
AutoChoice with_tangential_vertex_stage(AutoChoice c) {
  if (!reads_tangential_noise(c.estimate)) return c;
  const int iterations = detail::lengthen_vertex_stage(c.options);
  if (iterations == 0) return c;
  char buf[128];
  std::snprintf(buf, sizeof buf, "; tangential noise (share %.2g): vertex-iterations %d",
                c.estimate.tangential_share, iterations);
  c.reason += buf;
  return c;
}

AutoChoice rule_choice(const MeshEstimate& estimate, std::string_view method) {
  const MethodInfo& m = method_info(method);  // throws for an unknown method
  AutoChoice c{method_defaults(m.name), estimate, {}, {}};
  if (estimate.samples == 0) {
    c.reason = "no noise estimate (no vertex has a neighbourhood to fit: mesh too small): " +
               std::string(m.name) + "'s defaults";
    return c;
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, "estimated noise level %.3g mean edge lengths, feature score %.3g",
                estimate.noise_level, estimate.feature_score);
  c.reason = buf;
  if (m.name == "rhm") {
    const detail::RhmCandidate& r = detail::kRhmByLevel;
    c.options = r.options(estimate.noise_level, 0);
    const RhmOptions& x = std::get<RhmOptions>(c.options);
    std::snprintf(buf, sizeof buf, " -> sigma-s %.3g (%g x the level within [%g, %g]), radius %g",
                  x.sigma_s, r.sigma_s_per_level, r.sigma_s_lo, r.sigma_s_hi, x.radius);
    c.reason += buf;
    validate(c.options);
    return c;
  }
  std::string set;
  for (const Rule& r : kRules) {
    if (r.method != m.name) continue;
    double v = evaluate(r, estimate);
    if (find_parameter(m, r.parameter)->kind == ParameterKind::Integer) v = std::round(v);
    set_parameter(c.options, r.parameter, v);
    std::snprintf(buf, sizeof buf, "%s%s %.3g", set.empty() ? "" : ", ",
                  std::string(r.parameter).c_str(), v);
    set += buf;
  }
  c.reason += set.empty() ? "; no fitted rule for " + std::string(m.name) + ": its defaults"
                          : " -> " + set + " (rule fitted on seeded noise, docs/methods/auto.md)";
  validate(c.options);
  return c;
}

// The reason's clause for a trial that found no patch to run on.
std::string nothing_tried(const SelectOptions& select) {
  return "; nothing tried (no patch of " + std::to_string(select.patch_faces) +
         " faces to try on): the rule's values";
}

// RHM's settings of the trial's method level with their re-noise scores, comma-separated
// ("rhm (rhm: sigma-s 0.71, radius 2) 1.02, ..."; probes, which only a margin adds, marked).
std::string rhm_scores(const Selection& s) {
  std::string out;
  char buf[256];
  for (const SelectCandidate& t : s.candidates) {
    if (!std::holds_alternative<RhmOptions>(t.options)) continue;
    std::snprintf(buf, sizeof buf, "%s%s%s (%s) %.3g", out.empty() ? "" : ", ",
                  t.probe ? "probe " : "", t.label.c_str(), describe(t.options).c_str(),
                  t.method_score);
    out += buf;
  }
  return out;
}

// `--method rhm`: from the method level's noise floor on, the RHM setting the method level ranks
// first (the trial of ASO's candidates, whose results are the stand-ins, then RHM's settings
// scored against them), the one auto puts against ASO's winner; below it the rule's.
AutoChoice rhm_trial(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                     const MeshEstimate& e, const SelectOptions& select, AutoChoice c,
                     const ProgressCallback& progress) {
  if (e.samples == 0 || !(e.noise_level >= select.method_min_noise)) {
    if (e.samples > 0) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "; RHM's settings not tried (noise level below %g)",
                    select.method_min_noise);
      c.reason += buf;
    }
    return c;
  }
  SelectOptions o = select;
  o.methods = SelectMethods::AsoAndRhm;  // RHM's settings are ranked in the method level
  o.criterion = SelectCriterion::Renoise;  // SURE's runs would not change RHM's ranking
  const AsoOptions aso = std::get<AsoOptions>(rule_choice(e, "aso").options);
  c.selection = select_aso_options(V, F, topo, e, aso, o, progress);
  const Selection& s = c.selection;
  if (s.rhm_chosen < 0) {
    c.reason += nothing_tried(select);
    return c;
  }
  char buf[256];
  std::snprintf(buf, sizeof buf, "; RHM's settings tried on %d patches (%d faces), score = "
                "re-noised MSAE against each of ASO's %d candidates' results / the best one's "
                "(geometric mean) x exp(%g x residual correlation):",
                s.patches, s.faces, s.first_stage, o.correlation_weight);
  c.reason += buf + (" " + rhm_scores(s));
  const SelectCandidate& won = s.candidates[static_cast<size_t>(s.rhm_chosen)];
  c.reason += " -> " + won.label;
  c.options = won.options;
  return c;
}

// `--method M` for M with a TrialGrid: the setting of the grid that the trial ranks first; the
// rule's values where nothing is tried.
AutoChoice grid_trial(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                      const MeshEstimate& e, const SelectOptions& select, const TrialGrid& g,
                      AutoChoice c, const ProgressCallback& progress) {
  std::vector<SelectCandidate> settings;
  char buf[256];
  for (double a : g.a_values)
    for (double b : g.b_values) {
      SelectCandidate t;
      t.options = method_defaults(g.method);
      set_parameter(t.options, g.a, a);
      set_parameter(t.options, g.b, b);
      std::snprintf(buf, sizeof buf, "%s %g, %s %g", std::string(g.a).c_str(), a,
                    std::string(g.b).c_str(), b);
      t.label = buf;
      settings.push_back(std::move(t));
    }
  const AsoOptions aso = std::get<AsoOptions>(rule_choice(e, "aso").options);
  c.selection = select_method_settings(V, F, topo, e, aso, settings, select, progress);
  const Selection& s = c.selection;
  if (s.patches == 0) {
    c.reason += nothing_tried(select);
    return c;
  }
  std::snprintf(buf, sizeof buf, "; %zu settings of %s tried on %d patches (%d faces), score = "
                "re-noised MSAE against each of ASO's %d candidates' results / the best one's "
                "(geometric mean) x exp(%g x residual correlation), the best three:",
                settings.size(), std::string(g.method).c_str(), s.patches, s.faces,
                s.first_stage, select.correlation_weight);
  c.reason += buf;
  std::vector<size_t> order;
  for (size_t i = static_cast<size_t>(s.first_stage); i < s.candidates.size(); ++i)
    order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](size_t i, size_t j) {
    return s.candidates[i].method_score < s.candidates[j].method_score;
  });
  for (size_t j = 0; j < std::min<size_t>(3, order.size()); ++j) {
    const SelectCandidate& t = s.candidates[order[j]];
    std::snprintf(buf, sizeof buf, "%s %s %.3g", j ? "," : "", t.label.c_str(), t.method_score);
    c.reason += buf;
  }
  const SelectCandidate& won = s.candidates[static_cast<size_t>(s.chosen)];
  c.reason += " -> " + won.label;
  c.options = won.options;
  return c;
}

AutoChoice choose_from_mesh(const VerticesRef& V, const FacesRef& F, std::string_view method,
                            const SelectOptions& select, const ProgressCallback& progress) {
  method_info(method);  // an unknown method fails before the estimate's cost
  select.validate();
  validate_mesh(TriMeshRef{V, F});  // a bad mesh fails here, not as a missing estimate
  // One topology for the estimate and the trial's patches.
  const Topology topo = build_topology(F, static_cast<int>(V.rows()));
  MeshEstimate e;       // samples 0: no estimate, the method's defaults
  try {
    e = estimate(V, F, topo);
  } catch (const InvalidMeshError&) {
    // Too small to fit, or a zero mean edge length: the method's own checks decide what to do.
  }
  if (progress) progress(Progress{"auto", 1, 0, 0.0});  // the estimate done: a caller may cancel
  // The trial's steps follow the estimate's.
  const ProgressCallback trial_progress =
      progress ? ProgressCallback([&progress](const Progress& p) {
                   progress(Progress{p.stage, p.iteration + 1, p.max_iterations, p.residual});
                 })
               : ProgressCallback{};
  // Impulsive noise: noise_level reads the unmoved bulk (its large moves are dropped as
  // outliers), which sets too high an alpha and keeps the method level out; the RMS with the
  // outliers kept is what the rule, the re-noising and RHM's sigma-s need (docs/methods/auto.md,
  // "Impulsive noise"). Gaussian noise has no outliers to speak of, so it is unchanged.
  const MeshEstimate measured = e;
  const bool impulsive = e.samples > 0 && e.outlier_share > kImpulsiveShare;
  if (impulsive)
    e.noise_level = std::max(e.noise_level, std::min(e.rms_level, kImpulsiveCap * e.noise_level));
  AutoChoice c = rule_choice(e, method);
  c.estimate = measured;
  if (impulsive) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "impulsive (%.2g %% of the offsets beyond 5 deviations): the "
                  "RMS level %.3g used as the noise level; ", 100 * e.outlier_share, e.rms_level);
    c.reason = buf + c.reason;
  }
  if (std::holds_alternative<RhmOptions>(c.options)) return rhm_trial(V, F, topo, e, select, c, trial_progress);
  if (const TrialGrid* g = trial_grid(method_info(method).name); g && e.samples > 0)
    return grid_trial(V, F, topo, e, select, *g, c, trial_progress);
  const AsoOptions* rule = std::get_if<AsoOptions>(&c.options);
  if (!rule || e.samples == 0) return c;
  c.selection = select_aso_options(V, F, topo, e, *rule, select, trial_progress);
  const Selection& s = c.selection;
  if (s.patches == 0) {
    c.reason += nothing_tried(select);
    return c;
  }
  const SelectCandidate& won = s.candidates[static_cast<size_t>(s.chosen)];
  char buf[256];
  // No seconds here: the reason is the same on every run (the CLI's JSON has them apart).
  std::snprintf(buf, sizeof buf, "; tried on %d patches (%d faces), score = re-noised MSAE "
                "against the %s result / the best one's x exp(%g x residual correlation):",
                s.patches, s.faces, std::string(enum_name(select.stand_in)).c_str(),
                select.correlation_weight);
  c.reason += buf;
  // Stage 1's candidates come first (ASO's five, and bnf-global below the method level's
  // floor); any after them are stage 2's, which runs only with ASO's five in stage 1 (so there
  // n_stage1 counts ASO's results).
  const size_t n_stage1 = static_cast<size_t>(s.first_stage);
  const bool method_level = s.candidates.size() > n_stage1;
  const SelectCandidate& aso_won = s.candidates[static_cast<size_t>(s.aso_chosen)];
  for (size_t i = 0; i < n_stage1; ++i) {
    const SelectCandidate& t = s.candidates[i];
    std::snprintf(buf, sizeof buf, " %s (%s) %.3g%s", t.label.c_str(), describe(t.options).c_str(),
                  t.score, i + 1 == n_stage1 ? "" : ",");
    c.reason += buf;
  }
  const bool bnf_won = !method_level && &won != &aso_won;
  // Below the floor SURE decides where it ran (ASO's winner then carries one), else the score
  // or the smooth regime's switch.
  const bool by_sure = !method_level && aso_won.sure_contender;
  const bool by_score = bnf_won && !by_sure && won.score < aso_won.score;
  c.reason += " -> " + (by_score ? won.label : aso_won.label);
  if (select.methods == SelectMethods::AsoAndRhm && !method_level) {
    std::snprintf(buf, sizeof buf, "; method level not tried (noise level below %g): ",
                  select.method_min_noise);
    c.reason += buf;
    // Where SURE decided (the smooth regime's switch, or thin faces' first-order candidate),
    // its contenders carry a SURE: ASO's winner first.
    if (by_sure) {
      char line[768];
      std::snprintf(line, sizeof line, "%s by SURE of the vertex positions (Monte-Carlo, per "
                    "vertex, in units of the noise variance%s): %s (%s) %.3g",
                    select.tries_first_order(s.thin_share)
                        ? ("thin faces (" + percent(s.thin_share) + ")").c_str()
                        : "the smooth regime",
                    s.every_axis ? " per axis" : "", aso_won.label.c_str(),
                    describe(aso_won.options).c_str(), aso_won.sure);
      c.reason += line;
      for (size_t i = 0; i < n_stage1; ++i) {
        const SelectCandidate& t = s.candidates[i];
        if (!t.sure_contender || &t == &aso_won) continue;
        std::snprintf(line, sizeof line, ", %s (%s) %.3g", t.label.c_str(),
                      describe(t.options).c_str(), t.sure);
        c.reason += line;
      }
      c.reason += " -> ";
    }
    if (!bnf_won) c.reason += "aso kept";
    else if (std::holds_alternative<AsoOptions>(won.options))
      c.reason += won.label + ": " + describe(won.options) + " (aso kept)";
    else
      c.reason += std::string(by_score || by_sure ? "" : "the smooth regime runs ") +
                  describe(won.options) + " (method " + std::string(method_name(won.options)) +
                  " instead of aso)";
  }
  if (method_level && select.criterion == SelectCriterion::Sure) {
    // RHM's settings are stage 2's (after n_stage1); under SURE there are no probes.
    const std::string rhm = rhm_scores(s);
    std::string sure;
    std::snprintf(buf, sizeof buf, "%s (%s) %.3g", aso_won.label.c_str(),
                  describe(aso_won.options).c_str(), aso_won.sure);
    sure = buf;
    for (size_t i = n_stage1; i < s.candidates.size(); ++i) {
      const SelectCandidate& t = s.candidates[i];
      if (!t.sure_contender) continue;
      std::snprintf(buf, sizeof buf, ", %s (%s) %.3g", t.label.c_str(), describe(t.options).c_str(),
                    t.sure);
      sure += buf;
      if (std::holds_alternative<BnfGlobalOptions>(t.options) && select.bnf_sure_weight != 1) {
        std::snprintf(buf, sizeof buf, " (judged x %g)", select.bnf_sure_weight);
        sure += buf;
      }
    }
    std::snprintf(buf, sizeof buf, "; RHM's settings by re-noised MSAE against each of the %zu ASO "
                  "results / the best one's (geometric mean) x exp(%g x residual correlation): ",
                  n_stage1, select.correlation_weight);
    c.reason += buf + rhm + "; method level by SURE of the vertex positions (Monte-Carlo, per "
                "vertex, in units of the noise variance" +
                (s.every_axis ? std::string(" per axis, the error counted along every axis for "
                                            "tangential noise")
                              : std::string()) +
                "): " + sure + " -> " + won.label +
                (std::holds_alternative<AsoOptions>(won.options)
                     ? (std::get<AsoOptions>(won.options).norm == RegularizerNorm::L1
                            ? std::string(" (aso kept)")
                            : " (aso kept, norm " +
                                  std::string(enum_name(std::get<AsoOptions>(won.options).norm)) + ")")
                     : " (method " + std::string(method_name(won.options)) + " instead of aso)");
  } else if (method_level) {
    std::snprintf(buf, sizeof buf, "; method level, score = re-noised MSAE against each of the %zu "
                  "ASO results / the best one's (geometric mean) x exp(%g x residual correlation): %s %.3g",
                  n_stage1, select.correlation_weight, aso_won.label.c_str(), aso_won.method_score);
    c.reason += buf;
    for (size_t i = n_stage1; i < s.candidates.size(); ++i) {
      const SelectCandidate& t = s.candidates[i];
      std::snprintf(buf, sizeof buf, ", %s%s (%s) %.3g", t.probe ? "probe " : "", t.label.c_str(),
                    describe(t.options).c_str(), t.method_score);
      c.reason += buf;
      if (!t.probe && t.neighbour >= 0) {
        std::snprintf(buf, sizeof buf, ", with its upper neighbour %.3g", t.margin_score);
        c.reason += buf;
      }
    }
    if (&won == &aso_won) {
      c.reason += " -> " + won.label + " (aso kept)";
    } else {
      std::snprintf(buf, sizeof buf, " -> %s (method %s instead of aso: it re-denoises the "
                    "patches closer to ASO's own results than ASO's winner does)", won.label.c_str(),
                    std::string(method_name(won.options)).c_str());
      c.reason += buf;
    }
  }
  c.options = won.options;
  return c;
}

}  // namespace

AutoChoice choose_options(const MeshEstimate& estimate, std::string_view method) {
  return with_tangential_vertex_stage(with_fold_repair(rule_choice(estimate, method)));
}

AutoChoice choose_options(const VerticesRef& V, const FacesRef& F, std::string_view method,
                          const SelectOptions& select, const ProgressCallback& progress) {
  validate_mesh(TriMeshRef{V, F});
  // Spikes held out, as denoise() holds them out (denoise.h): the choice is the near part's.
  const FarHoldOut far = hold_out_far_faces(TriMeshRef{V, F});
  if (far.held_out())
    return with_tangential_vertex_stage(
        with_fold_repair(choose_from_mesh(far.mesh.V, far.mesh.F, method, select, progress)));
  return with_tangential_vertex_stage(
      with_fold_repair(choose_from_mesh(V, F, method, select, progress)));
}

}  // namespace meshdenoise
