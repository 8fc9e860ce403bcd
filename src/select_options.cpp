#include "meshdenoise/select_options.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <random>
#include <utility>

#include "meshdenoise/denoise.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/shapes.h"
#include "meshdenoise/topology.h"
#include "rhm_candidates.h"
#include "select_margin.h"
#include "tangential_noise.h"
#include "timer.h"

namespace meshdenoise {

void SelectOptions::validate() const {
  check_parameters(*this, "select");
  if (rhm_margin != 0 && !(rhm_margin > 1))
    throw InvalidParameterError("select: select-rhm-margin = " + format_number(rhm_margin) +
                                " must be 0 (off) or above 1");
  if (rhm_margin != 0 && criterion == SelectCriterion::Sure)
    throw InvalidParameterError("select: select-rhm-margin applies to select-criterion renoise "
                                "only, not sure");
}

namespace {

// topo: (V, F)'s topology, or null to build it here if the patches need it.
std::vector<TriMesh> patches_of(const VerticesRef& V, const FacesRef& F, const Topology* given,
                                const SelectOptions& o) {
  const int nf = static_cast<int>(F.rows());
  if (o.patches == 0) return {};
  if (static_cast<long long>(o.patches) * o.patch_faces >= nf)
    return {TriMesh{Vertices(V), Faces(F)}};
  std::optional<Topology> built;
  if (!given) built.emplace(build_topology(F, static_cast<int>(V.rows())));
  const Topology& topo = given ? *given : *built;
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

// RHM's candidates under SelectMethods::AsoAndRhm: detail::kRhmCandidates (rhm_candidates.h).
using detail::RhmCandidate;
using detail::kRhmCandidates;
// The trial's re-noise level on inputs that read as clean (or nearly): noise_level is 0 where
// the residual is all detail (estimate.h, detail_ratio), and a clean input must still choose
// between a candidate that keeps its detail and one that smooths it. At 0.01 the choice is that
// of the trial at the levels the estimate read on such meshes before it told detail apart
// (0.001-0.02: bnf-global at its highest fidelity on organic meshes, ASO on CAD parts).
constexpr double kRenoiseFloor = 0.01;
constexpr size_t kAsoCandidates = 5;  // rule, rule-sharp, rule-smooth, cad, smooth
constexpr size_t kRuleSmooth = 2;     // the rule's alpha with preset smooth's sigma
constexpr size_t kSmooth = 4;         // preset smooth among them

// SelectSmooth::BnfGlobal: the global bilateral normal filter's setting for the smooth regime
// below the method level's noise floor. sigma-s 1 and lambda 0.05 at noise 0.12-0.25 come from a
// grid (lambda 0.01-0.1, sigma-s 0.5-2) on six organic shared meshes outside the held-out set
// (bear, diplodocus, mannequin-devil, ChineseDragon-10kv, camel, lion-head), where its MSAE was
// 0.60-0.75 x ASO smooth's at noise 0.1-0.3. Below, the fidelity rises as lambda = c / level:
// fixed at 0.05 it smoothed nearly clean inputs to 1.1-5x their own MSAE, and on the same six
// meshes at noise 0-0.1 the best lambda grew as the level fell (docs/methods/auto.md, "The smooth
// regime at low noise"). Its vertex stage is ASO's (Zhang et al. 2018, 30 iterations), not
// bnf-global's default (Sun et al. 2007, 10): under random-direction noise Sun's left hundreds of
// flipped faces (bunny at 0.3: 89e-3 against 25e-3).
// Fine detail wants more fidelity than its noise level alone says: lambda = c (1 + b min(q,
// q_max)) / level, q = detail_share / (1 - detail_share) the detail's variance over the noise's
// (MeshEstimate). Fitted by scripts/bnf-lambda-fit.py on docs/results/studies/bnf-lambda (ten
// organic meshes at noise 0.05 / 0.1 / 0.2 and random 0.2, a lambda grid 0.03-0.7): 0.90 x the
// MSAE of the former rule (0.006 / level on the estimate before its detail step; c / level
// refitted on the present estimate: 0.93 x), leave-one-mesh-out 0.92 x (the per-input best:
// 0.85 x). In auto, against the same estimate with the former rule: gargoyle at 0.05 29.0 ->
// 11.1e-3 (the input: 17.8e-3), the decimated dragon 88.3 -> 49.5e-3 (input 42.2e-3).
struct SmoothBnfGlobal {
  double lambda_times_level;   // c
  double detail_gain;          // b
  double detail_cap;           // q_max
  double lambda_lo, lambda_hi;
  double sigma_s;
  // lo: lambda_lo below the method level's floor; above it, as one of SURE's contenders, the
  // rule reaches below that, down to bnf-global's default (0.0175 at level 0.4, 0.01 at 0.7).
  double lambda(const MeshEstimate& e, double lo) const {
    const double share = std::clamp(e.detail_share, 0.0, 1.0);
    const double q = share >= detail_cap / (1 + detail_cap) ? detail_cap : share / (1 - share);
    return std::clamp(lambda_times_level * (1 + detail_gain * q) / std::max(e.noise_level, 1e-12),
                      lo, lambda_hi);
  }
};
constexpr SmoothBnfGlobal kSmoothBnfGlobal{0.007, 4.0, 2.0, 0.05, 0.7, 1.0};

// Stage 2 under SelectCriterion::Sure: ASO with the quadratic norm on preset smooth, sigma 1, at
// the alphas that were best at noise 0.4 (1) and 0.7 (0.5) in docs/results/studies/quadratic
// (stage 2 runs from noise 0.25; alpha 2, best at 0.2-0.3, won 1 and lost 3 of its 4 picks on
// the held-out and other meshes, docs/results/auto/sure).
struct QuadraticCandidate {
  const char* label;
  double alpha;
};
constexpr QuadraticCandidate kQuadraticCandidates[] = {
    {"quadratic", 1.0}, {"quadratic-strong", 0.5}};
// The step of SURE's finite difference, in noise standard deviations: small enough to measure the
// local slope, large enough for ASO's dynamic weights (0.05-0.3 agreed within 0.02 on fandisk-0.3
// and gargoyle-0.4, docs/methods/auto.md).
constexpr double kSureStep = 0.3;

// Monte-Carlo SURE per vertex in units of s^2: D0 = f(y) for y = P.V, D1 = f(y + eps B); noise
// of standard deviation s along `dims` axes per vertex (1: the normal, B = +-normals; 3: every
// axis, B = +-1 per coordinate).
double sure_risk(const TriMesh& P, const Vertices& D0, const Vertices& D1, const Vertices& B,
                 double s, double eps, int dims) {
  const double nv = static_cast<double>(P.V.rows());
  const double fit = (P.V - D0).squaredNorm();
  const double divergence = (B.array() * (D1 - D0).array()).sum() / eps;
  return (fit - dims * nv * s * s + 2 * s * s * divergence) / (nv * s * s);
}

// Every N-step solved to 1e-6 (cg_tolerance 0) in the trial; other methods as they are.
MethodOptions exact(MethodOptions x) {
  if (AsoOptions* a = std::get_if<AsoOptions>(&x)) a->cg_tolerance = 0;
  return x;
}

// The trial's parallel phases (candidates, re-noised stand-ins, SURE's perturbed runs), after
// each of which select() reports progress; some inputs skip the later ones.

// Runs job(j) for j in [0, count) over the threads, one job at a time each (the trial's runs are
// small: parallel inside them, the threads would meet every few microseconds). Every library
// result is the same for any number of threads, so the jobs' results do not depend on the
// split. The first exception of a job is rethrown after all have finished.
template <class Job>
void run_jobs(size_t count, const Job& job) {
  std::exception_ptr error;
#pragma omp parallel for schedule(dynamic, 1)
  for (size_t j = 0; j < count; ++j) {
    try {
      job(j);
    } catch (...) {
#pragma omp critical(meshdenoise_select_error)
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
}

// exp(mean over stand-ins k of log(r[i][k] / min_j r[j][k]) + w x correlation[i]) for each i.
std::vector<double> ratio_scores(const std::vector<std::vector<double>>& r,
                                 const std::vector<double>& correlation, double w) {
  const size_t m = r.front().size();
  std::vector<double> best(m, std::numeric_limits<double>::infinity()), out;
  for (const auto& ri : r)
    for (size_t k = 0; k < m; ++k) best[k] = std::min(best[k], ri[k]);
  for (size_t i = 0; i < r.size(); ++i) {
    double log_ratio = 0;
    for (size_t k = 0; k < m; ++k)
      log_ratio += std::log(std::max(r[i][k], 1e-300) / std::max(best[k], 1e-300));
    out.push_back(std::exp(log_ratio / static_cast<double>(m) + w * correlation[i]));
  }
  return out;
}

// select_aso_options, and with `settings` select_method_settings (stage 2 ranks those alone).
Selection select(const VerticesRef& V, const FacesRef& F, const Topology* topo,
                 const MeshEstimate& e, const AsoOptions& rule, const SelectOptions& o,
                 const std::vector<SelectCandidate>& settings, const ProgressCallback& progress) {
  int phase = 0;  // after each parallel phase, where the caller may cancel
  const auto checkpoint = [&] {
    if (progress) progress(Progress{"auto", ++phase, 0, 0.0});
  };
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
  s.first_stage = static_cast<int>(kAsoCandidates);
  const bool sure = o.criterion == SelectCriterion::Sure;
  // Stage 2 from the noise floor on; below it, bnf-global in stage 1.
  const bool ranking = !settings.empty();  // select_method_settings
  const bool method_level = !ranking && o.methods == SelectMethods::AsoAndRhm && e.samples > 0 &&
                            e.noise_level >= o.method_min_noise;
  if (method_level) {
    if (sure)
      for (const QuadraticCandidate& q : kQuadraticCandidates) {
        AsoOptions x = smooth;
        x.norm = RegularizerNorm::Quadratic;
        x.sigma = 1.0;
        x.alpha = q.alpha;
        add(q.label, x);
      }
    const double m = o.rhm_margin;
    for (const RhmCandidate& r : kRhmCandidates) {
      if (r.mid && m == 0) continue;
      add(r.label, r.options(e.noise_level, m));
    }
    // Each contender's upper neighbour: another contender when one is there, else a probe.
    const size_t contenders = m == 0 ? 0 : s.candidates.size();
    for (size_t i = kAsoCandidates; i < contenders; ++i) {
      if (!std::holds_alternative<RhmOptions>(s.candidates[i].options)) continue;
      RhmOptions up = std::get<RhmOptions>(s.candidates[i].options);
      up.sigma_s = std::min(up.sigma_s * m, 2.0);
      for (size_t j = kAsoCandidates; j < s.candidates.size(); ++j) {
        const RhmOptions* y = std::get_if<RhmOptions>(&s.candidates[j].options);
        if (!y) continue;
        if (y->radius == up.radius && std::abs(y->sigma_s - up.sigma_s) <= 1e-9 * up.sigma_s)
          s.candidates[i].neighbour = static_cast<int>(j);
      }
      if (s.candidates[i].neighbour < 0) {
        s.candidates[i].neighbour = static_cast<int>(s.candidates.size());
        add("", up);
        s.candidates.back().label = s.candidates[i].label + "-up";
        s.candidates.back().probe = true;
      }
    }
  }
  // Below the floor, bnf-global joins ASO's five in stage 1 (docs/methods/auto.md, "The smooth
  // regime at low noise"): the re-noise score keeps ASO on CAD parts and takes it on organic ones.
  auto add_bnf_global = [&](double lambda_lo) {
    BnfGlobalOptions g;
    g.lambda = kSmoothBnfGlobal.lambda(e, lambda_lo);
    g.sigma_s = kSmoothBnfGlobal.sigma_s;
    g.vertex = smooth.vertex;  // ASO's vertex stage
    add("bnf-global", g);
    return s.candidates.size() - 1;
  };
  size_t bnf = 0;  // its index when present (never 0)
  size_t first_order = 0;  // the same
  if (!ranking && o.methods == SelectMethods::AsoAndRhm &&
      o.smooth_method == SelectSmooth::BnfGlobal && !method_level && e.samples > 0) {
    bnf = add_bnf_global(kSmoothBnfGlobal.lambda_lo);
    // On thin faces ASO's second-order operator fails and its first-order one does not
    // (docs/methods/aso.md, Known behaviour): that one joins, and SURE decides below.
    s.thin_share = F.rows() == 0 ? 0.0 : count_thin_faces(V, F) / static_cast<double>(F.rows());
    if (o.tries_first_order(s.thin_share)) {
      AsoOptions g = smooth;
      g.regularizer = RegularizerOperator::Gradient;
      add("first-order", g);
      first_order = s.candidates.size() - 1;
    }
    s.first_stage = static_cast<int>(s.candidates.size());
  }
  // From the floor on, under SURE, bnf-global at the same rule is one more of SURE's contenders
  // (docs/methods/auto.md, "bnf-global above the floor"): on organic shapes at noise 0.3-0.5 it
  // beat ASO's low-pass and RHM, and SURE kept it off the CAD parts.
  size_t bnf_sure = 0;  // its index when present (never 0)
  if (method_level && sure && o.smooth_method == SelectSmooth::BnfGlobal)
    bnf_sure = add_bnf_global(BnfGlobalOptions{}.lambda);
  for (const SelectCandidate& c : settings) {
    validate(c.options);
    add(c.label.c_str(), c.options);
  }
  // Random-direction noise: SURE along every axis, at the estimated level per axis (estimate.h,
  // tangential_share); the re-noising stays along the normals (docs/methods/auto.md).
  const bool tangential =
      o.noise_model == SelectNoiseModel::Estimate && reads_tangential_noise(e);
  s.every_axis = tangential;
  if (tangential)  // the candidates as auto would run them: the longer vertex stage
    for (SelectCandidate& c : s.candidates) detail::lengthen_vertex_stage(c.options);
  const std::vector<TriMesh> patches = patches_of(V, F, topo, o);
  if (patches.empty() || e.samples == 0 || !(e.noise_level >= 0)) return s;
  const double scale = 1.0 / static_cast<double>(patches.size());
  const size_t n = s.candidates.size();
  switch (o.stand_in) {
    case SelectStandIn::Rule: s.stand_ins = {0}; break;
    case SelectStandIn::RuleAndSmooth: s.stand_ins = {0, kSmooth}; break;
    case SelectStandIn::Every: s.stand_ins = {0, 1, 2, 3, 4}; break;
  }
  // The trial solves every N-step to 1e-6 (cg_tolerance 0, exact()): candidates differ by a few
  // percent, and the inexact default moves single runs by as much (docs/methods/aso.md, "Solver
  // accuracy"); the patches are small, so this costs little. The chosen options keep the default.
  // D[p][i]: candidate i's result on patch p; R[p][k]: ASO candidate k's result re-noised (the
  // same seeded noise for every candidate); memo[p][i][k]: candidate i's MSAE against D[p][k]
  // from R[p][k], each computed once.
  const size_t np = patches.size();
  std::vector<std::vector<Vertices>> D(np, std::vector<Vertices>(n));
  std::vector<std::vector<double>> correlation(np, std::vector<double>(n, 0.0));
  run_jobs(np * n, [&](size_t j) {
    const size_t p = j / n, i = j % n;
    D[p][i] = denoise(patches[p], exact(s.candidates[i].options)).V;
    correlation[p][i] = residual_correlation(patches[p], D[p][i]);
  });
  checkpoint();
  std::vector<std::vector<TriMesh>> R(np);
  std::vector<std::vector<std::vector<double>>> memo(np);
  for (size_t p = 0; p < np; ++p) {
    const TriMesh& P = patches[p];
    s.faces += static_cast<int>(P.F.rows());
    for (size_t i = 0; i < n; ++i) s.candidates[i].correlation += scale * correlation[p][i];
    NoiseOptions no;
    no.level = std::max(e.noise_level, kRenoiseFloor);
    no.seed = static_cast<std::uint64_t>(o.seed) + p;
    for (size_t k = 0; k < kAsoCandidates; ++k) R[p].push_back({add_noise(D[p][k], P.F, no), P.F});
    memo[p].assign(n, std::vector<double>(kAsoCandidates, -1.0));
  }
  // Fills memo for the (candidate, stand-in) pairs, all patches, as parallel jobs.
  auto compute = [&](const std::vector<std::pair<size_t, size_t>>& pairs) {
    std::vector<std::pair<size_t, size_t>> todo;  // (p, index into pairs), not yet computed
    for (size_t p = 0; p < np; ++p)
      for (size_t q = 0; q < pairs.size(); ++q)
        if (memo[p][pairs[q].first][pairs[q].second] < 0) todo.emplace_back(p, q);
    run_jobs(todo.size(), [&](size_t j) {
      const auto [p, q] = todo[j];
      const auto [i, k] = pairs[q];
      memo[p][i][k] = normal_error(denoise(R[p][k], exact(s.candidates[i].options)).V, D[p][k],
                                   patches[p].F).msae;
    });
    checkpoint();
  };
  auto renoise = [&](size_t i, size_t k) {  // mean over the patches, in patch order
    double sum = 0;
    for (size_t p = 0; p < np; ++p) sum += scale * memo[p][i][k];
    return sum;
  };
  s.patches = static_cast<int>(patches.size());
  // Stage 2's re-noise score of `contenders`: each one's re-noised MSAEs against all five ASO
  // results (method_renoise) as ratios to the best, combined, x exp(w x correlation).
  auto method_scores = [&](const std::vector<size_t>& contenders) {
    std::vector<std::vector<double>> r2;
    std::vector<double> c2;
    std::vector<std::pair<size_t, size_t>> pairs2;
    for (size_t i : contenders)
      for (size_t k = 0; k < kAsoCandidates; ++k) pairs2.emplace_back(i, k);
    compute(pairs2);
    for (size_t i : contenders) {
      SelectCandidate& c = s.candidates[i];
      for (size_t k = 0; k < kAsoCandidates; ++k) c.method_renoise.push_back(renoise(i, k));
      if (i >= kAsoCandidates) c.renoise_msae = c.method_renoise.front();
      r2.push_back(c.method_renoise);
      c2.push_back(c.correlation);
    }
    const std::vector<double> score2 = ratio_scores(r2, c2, o.correlation_weight);
    for (size_t j = 0; j < contenders.size(); ++j)
      s.candidates[contenders[j]].method_score = score2[j];
    return score2;
  };
  if (ranking) {  // select_method_settings: ASO's five are stand-ins only, not scored
    std::vector<size_t> contenders;
    for (size_t i = kAsoCandidates; i < n; ++i) contenders.push_back(i);
    const std::vector<double> score = method_scores(contenders);
    size_t best = 0;  // the first smallest
    for (size_t j = 1; j < score.size(); ++j)
      if (score[j] < score[best]) best = j;
    s.chosen = static_cast<int>(contenders[best]);
    s.seconds = clock.seconds();
    return s;
  }
  // Monte-Carlo SURE of `contenders` on the patches, into their SelectCandidate::sure (B along
  // preset smooth's vertex normals, or every axis for tangential noise; y + eps B is run anew).
  auto sure_of = [&](const std::vector<size_t>& contenders) {
    const double sd = e.noise_level * e.mean_edge_length, eps = kSureStep * sd;
    std::vector<Vertices> B(np);
    std::vector<TriMesh> Y(np);
    for (size_t p = 0; p < np; ++p) {
      std::mt19937_64 rng(static_cast<std::uint64_t>(o.seed) + p);
      if (tangential) {
        B[p].resize(patches[p].V.rows(), 3);
        for (Eigen::Index v = 0; v < B[p].rows(); ++v)
          for (int c = 0; c < 3; ++c) B[p](v, c) = (rng() >> 63) ? -1.0 : 1.0;
      } else {
        B[p] = vertex_normals(D[p][kSmooth], patches[p].F);
        for (Eigen::Index v = 0; v < B[p].rows(); ++v)
          if (rng() >> 63) B[p].row(v) *= -1.0;
      }
      Y[p] = {patches[p].V + eps * B[p], patches[p].F};
    }
    const size_t nc = contenders.size();
    std::vector<std::vector<double>> risk(np, std::vector<double>(nc, 0.0));
    run_jobs(np * nc, [&](size_t j) {
      const size_t p = j / nc, q = j % nc, i = contenders[q];
      const Vertices D1 = denoise(Y[p], exact(s.candidates[i].options)).V;
      risk[p][q] = sure_risk(patches[p], D[p][i], D1, B[p], sd, eps, tangential ? 3 : 1);
    });
    checkpoint();
    for (size_t q = 0; q < nc; ++q) {
      double sum = 0;
      for (size_t p = 0; p < np; ++p) sum += scale * risk[p][q];
      s.candidates[contenders[q]].sure = sum;
      s.candidates[contenders[q]].sure_contender = true;
    }
  };
  // SURE of `contenders`, and the first smallest of them chosen (ASO's winner comes first),
  // bnf-global's compared at its SURE x `bnf_weight`.
  auto choose_by_sure = [&](const std::vector<size_t>& contenders, double bnf_weight = 1) {
    sure_of(contenders);
    auto judged = [&](size_t i) {  // x weight, or / weight below 0: favoured either way
      const double x = s.candidates[i].sure;
      if (!std::holds_alternative<BnfGlobalOptions>(s.candidates[i].options)) return x;
      return x >= 0 ? x * bnf_weight : x / bnf_weight;
    };
    s.chosen = static_cast<int>(contenders.front());
    for (size_t i : contenders)
      if (judged(i) < judged(static_cast<size_t>(s.chosen))) s.chosen = static_cast<int>(i);
  };
  // Stage 1, among ASO's candidates (and bnf-global below the floor): each stand-in's re-noise
  // MSAEs as ratios to its best, combined by the geometric mean, x exp(w x correlation).
  const size_t n1 = static_cast<size_t>(s.first_stage);  // stage 1's candidates come first
  std::vector<std::vector<double>> r1;
  std::vector<double> c1;
  std::vector<std::pair<size_t, size_t>> pairs1;
  for (size_t i = 0; i < n1; ++i)
    for (int k : s.stand_ins) pairs1.emplace_back(i, static_cast<size_t>(k));
  compute(pairs1);
  for (size_t i = 0; i < n1; ++i) {
    SelectCandidate& c = s.candidates[i];
    for (int k : s.stand_ins) c.renoise.push_back(renoise(i, static_cast<size_t>(k)));
    c.renoise_msae = c.renoise.front();
    r1.push_back(c.renoise);
    c1.push_back(c.correlation);
  }
  const std::vector<double> score1 = ratio_scores(r1, c1, o.correlation_weight);
  for (size_t i = 0; i < n1; ++i) s.candidates[i].score = score1[i];
  for (size_t i = 0; i < kAsoCandidates; ++i)  // the first smallest
    if (score1[i] < score1[static_cast<size_t>(s.aso_chosen)]) s.aso_chosen = static_cast<int>(i);
  s.chosen = s.aso_chosen;
  // Below the method level's floor bnf-global wins where it scores best, and in the smooth
  // regime, where it does better than ASO on organic shapes (docs/methods/auto.md, "The smooth
  // regime at low noise"), SURE decides between the two: the re-noise score, whose stand-ins are
  // ASO's, rates bnf-global low even where it wins, but on CAD parts that ASO's smooth regime
  // takes the switch alone lost up to 19x (the same section). Under the re-noise criterion, or
  // on an input read as clean (no noise level to scale SURE), the regime alone switches.
  const bool smooth_regime = s.aso_chosen == static_cast<int>(kRuleSmooth) ||
                             s.aso_chosen == static_cast<int>(kSmooth);
  const double aso_score = s.candidates[static_cast<size_t>(s.aso_chosen)].score;
  const bool sure_below = sure && e.noise_level > 0;
  if (first_order && sure_below)
    choose_by_sure({static_cast<size_t>(s.aso_chosen), bnf, first_order});
  else if (first_order &&
             s.candidates[first_order].score < std::min(aso_score, s.candidates[bnf].score))
    s.chosen = static_cast<int>(first_order);
  else if (bnf && s.candidates[bnf].score < aso_score) s.chosen = static_cast<int>(bnf);
  else if (bnf && smooth_regime) {
    if (sure_below) choose_by_sure({static_cast<size_t>(s.aso_chosen), bnf});
    else s.chosen = static_cast<int>(bnf);
  }
  size_t best_rhm = n;  // stage 2 under SURE: the re-noise score's first RHM setting
  if (method_level) {
    // Stage 2, method level: ASO's winner against the other methods' candidates, each scored
    // against all five ASO results (sharp and smooth regimes both), so that no stand-in is the
    // output of the method being judged alone. (The quadratic norm's candidates of the SURE
    // criterion are not scored here: the L1 stand-ins count its smooth results as error. Under
    // it, only RHM's settings are ranked here, so ASO's winner is left out: a contender more or
    // less scales every other one's score by the same factor per stand-in.)
    std::vector<size_t> contenders;
    if (!sure) contenders.push_back(static_cast<size_t>(s.chosen));
    for (size_t i = kAsoCandidates; i < n; ++i)
      if (std::holds_alternative<RhmOptions>(s.candidates[i].options)) contenders.push_back(i);
    const std::vector<double> score2 = method_scores(contenders);
    // Indices into contenders: each one's neighbour, and which are probes.
    std::vector<int> neighbour(contenders.size(), -1);
    std::vector<char> probe(contenders.size(), 0);
    for (size_t j = 0; j < contenders.size(); ++j) {
      const SelectCandidate& c = s.candidates[contenders[j]];
      probe[j] = c.probe;
      if (c.neighbour < 0) continue;
      const auto at = std::find(contenders.begin(), contenders.end(),
                                static_cast<size_t>(c.neighbour));
      if (at != contenders.end()) neighbour[j] = static_cast<int>(at - contenders.begin());
    }
    const std::vector<double> margin = detail::margin_scores(score2, neighbour);
    for (size_t j = 0; j < contenders.size(); ++j)
      s.candidates[contenders[j]].margin_score = margin[j];
    // RHM's first: the ratios of the scores among RHM's settings do not depend on whether
    // ASO's winner is scored beside them (each stand-in's best scales all alike), so it is the
    // same under either criterion. Under SURE the pick is RHM's first, one of SURE's
    // contenders (no margin, no probe).
    for (size_t j = 0; j < contenders.size(); ++j) {
      if (!std::holds_alternative<RhmOptions>(s.candidates[contenders[j]].options) || probe[j])
        continue;
      if (s.rhm_chosen < 0 ||
          margin[j] < s.candidates[static_cast<size_t>(s.rhm_chosen)].margin_score)
        s.rhm_chosen = static_cast<int>(contenders[j]);
    }
    if (!contenders.empty()) {
      const size_t pick = contenders[detail::pick_with_margin(score2, neighbour, probe)];
      if (sure) best_rhm = pick;
      else s.chosen = static_cast<int>(pick);
    }
  }
  if (method_level && sure) {
    // Stage 2 by SURE, between the methods: ASO's winner, the quadratic norm and the RHM setting
    // the re-noise score ranks first among RHM's (SURE of the positions cannot rank RHM's
    // settings by their normals: on the held-out set it picked a worse one as often as a better).
    std::vector<size_t> contenders{static_cast<size_t>(s.aso_chosen)};
    for (size_t i = kAsoCandidates; i < n; ++i)
      if (std::holds_alternative<AsoOptions>(s.candidates[i].options) || i == best_rhm ||
          (bnf_sure && i == bnf_sure))
        contenders.push_back(i);
    choose_by_sure(contenders, o.bnf_sure_weight);
  }
  s.seconds = clock.seconds();
  return s;
}

}  // namespace

Selection select_aso_options(const VerticesRef& V, const FacesRef& F, const MeshEstimate& e,
                             const AsoOptions& rule, const SelectOptions& o) {
  return select(V, F, nullptr, e, rule, o, {}, {});
}

Selection select_aso_options(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                             const MeshEstimate& e, const AsoOptions& rule,
                             const SelectOptions& o, const ProgressCallback& progress) {
  check_topology(topo, V, F, "select_aso_options");
  return select(V, F, &topo, e, rule, o, {}, progress);
}

Selection select_method_settings(const VerticesRef& V, const FacesRef& F, const MeshEstimate& e,
                                 const AsoOptions& rule,
                                 const std::vector<SelectCandidate>& settings,
                                 const SelectOptions& o) {
  if (settings.empty())
    throw InvalidParameterError("select_method_settings: no settings to rank");
  return select(V, F, nullptr, e, rule, o, settings, {});
}

Selection select_method_settings(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                                 const MeshEstimate& e, const AsoOptions& rule,
                                 const std::vector<SelectCandidate>& settings,
                                 const SelectOptions& o, const ProgressCallback& progress) {
  if (settings.empty())
    throw InvalidParameterError("select_method_settings: no settings to rank");
  check_topology(topo, V, F, "select_method_settings");
  return select(V, F, &topo, e, rule, o, settings, progress);
}

}  // namespace meshdenoise
