#include "meshdenoise/choose_options.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "meshdenoise/denoise.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/shapes.h"

using namespace meshdenoise;

namespace {

TriMesh noisy(const TriMesh& m, double level, std::uint64_t seed = 1) {
  NoiseOptions o;
  o.level = level;
  o.seed = seed;
  return {add_noise(m.V, m.F, o), m.F};
}

double param(const MethodOptions& o, const char* name) {
  return std::get<double>(get_parameter(o, name));
}

double msae_with(const TriMesh& input, const TriMesh& clean, const MethodOptions& o) {
  return normal_error(denoise(input, o).V, clean.V, clean.F).msae;
}

MeshEstimate estimate_of(double noise_level, double feature_score) {
  MeshEstimate e;
  e.noise_level = noise_level;
  e.feature_score = feature_score;
  e.samples = 100;  // 0 would mean "no estimate"
  return e;
}

// Auto's fold repair: `both` where the noise reads tangential, else `new` (choose_options.cpp).
std::string auto_unfold(const AutoChoice& c) {
  return reads_tangential_noise(c.estimate) ? "both" : "new";
}

}  // namespace

TEST(ChooseOptions, MeshPathIsEstimateThenRuleThenTrial) {
  const TriMesh m = noisy(cad_part(12), 0.3);
  const AutoChoice a = choose_options(m.V, m.F, "aso");
  const MeshEstimate e = estimate(m.V, m.F);
  EXPECT_EQ(a.estimate.noise_level, e.noise_level);
  EXPECT_EQ(a.estimate.feature_score, e.feature_score);
  const AutoChoice b = choose_options(e, "aso");  // the rule alone
  ASSERT_GT(a.selection.patches, 0) << a.reason;
  const auto& rule = std::get<AsoOptions>(a.selection.candidates.front().options);
  EXPECT_EQ(rule.alpha, param(b.options, "alpha"));
  EXPECT_EQ(rule.sigma, param(b.options, "sigma"));
  // The result is the winner's options, field by field (ASO's or, where it switched, RHM's),
  // with the fold repair on (before and after the method); the candidates ran without it.
  // (This input reads a tangential share of 0.72, a misreading of a 1112-face part: the vertex
  // stage then runs 100 iterations, and the reason ends with that.)
  const MethodOptions& won = a.selection.candidates.at(static_cast<size_t>(a.selection.chosen)).options;
  ASSERT_EQ(method_name(a.options), method_name(won));
  const std::string tangential = "; tangential noise";
  const bool longer = a.reason.find(tangential) != std::string::npos;
  for (const ParameterInfo& p : method_info(method_name(won)).parameters)
    if (p.name != "unfold" && !(longer && p.name == "vertex-iterations"))
      EXPECT_EQ(get_parameter(a.options, p.name), get_parameter(won, p.name)) << p.name;
  if (longer) EXPECT_EQ(param(a.options, "vertex-iterations"), 100.0);
  EXPECT_EQ(get_parameter(won, "unfold"), ParameterValue(std::string("off")));
  EXPECT_EQ(get_parameter(a.options, "unfold"), ParameterValue(auto_unfold(a)));
  EXPECT_EQ(get_parameter(b.options, "unfold"), ParameterValue(auto_unfold(b)));
  // The rule's line, then the trial, then the repair (then the longer vertex stage, if any).
  const auto base = [&](const std::string& r) { return r.substr(0, r.find(tangential)); };
  const std::string repair = "; unfold " + auto_unfold(a);
  const std::string ra = base(a.reason), rb = base(b.reason);
  ASSERT_GT(rb.size(), repair.size());
  EXPECT_EQ(rb.substr(rb.size() - repair.size()), repair) << b.reason;
  EXPECT_EQ(ra.substr(ra.size() - repair.size()), repair) << a.reason;
  EXPECT_EQ(ra.rfind(rb.substr(0, rb.size() - repair.size()), 0), 0u) << a.reason;
  EXPECT_NE(a.reason.find("noise level"), std::string::npos) << a.reason;
  EXPECT_NE(a.reason.find("alpha"), std::string::npos) << a.reason;
  EXPECT_NE(a.reason.find("tried on"), std::string::npos) << a.reason;
  // Methods other than ASO have no trial: the mesh path is the rule's.
  const AutoChoice l = choose_options(m.V, m.F, "l0");
  EXPECT_EQ(l.selection.patches, 0);
  EXPECT_EQ(l.reason, choose_options(e, "l0").reason);
}

TEST(ChooseOptions, ReportsItsPhasesAndCanBeCancelled) {
  // Stage "auto" after the estimate and after each parallel phase of the trial; a throw from
  // the callback (Python: Ctrl-C) ends the choice there, and a later call gives the same result.
  const TriMesh m = noisy(cad_part(12), 0.3);
  std::vector<int> seen;
  const AutoChoice a = choose_options(m.V, m.F, "aso", {}, [&](const Progress& p) {
    EXPECT_EQ(p.stage, "auto");
    EXPECT_EQ(p.max_iterations, 0);  // not known beforehand
    seen.push_back(p.iteration);
  });
  ASSERT_GE(seen.size(), 3u);  // the estimate, then the trial's candidates and stand-ins at least
  for (size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], static_cast<int>(i) + 1);  // 1-based
  struct Stop {};
  int calls = 0;
  EXPECT_THROW(choose_options(m.V, m.F, "aso", {}, [&](const Progress&) {
                 if (++calls == 2) throw Stop{};
               }),
               Stop);
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(choose_options(m.V, m.F, "aso").reason, a.reason);
}

TEST(ChooseOptions, RhmFollowsTheLevelAndFromTheFloorTakesTheMethodLevelsSetting) {
  // The rule alone: sigma-s 1.75 x the level within [0.35, 1], radius 2.
  for (const auto& [level, sigma_s] : {std::pair{0.1, 0.35}, {0.4, 0.7}, {0.9, 1.0}}) {
    const AutoChoice c = choose_options(estimate_of(level, 0.05), "rhm");
    EXPECT_DOUBLE_EQ(param(c.options, "sigma-s"), sigma_s) << level;
    EXPECT_EQ(param(c.options, "radius"), 2.0);
  }
  // Below the method level's floor (0.25) nothing is tried.
  const TriMesh low = noisy(cad_part(12), 0.1);
  const AutoChoice l = choose_options(low.V, low.F, "rhm");
  EXPECT_EQ(l.selection.patches, 0);
  EXPECT_EQ(l.selection.rhm_chosen, -1);
  EXPECT_NE(l.reason.find("not tried"), std::string::npos) << l.reason;
  EXPECT_DOUBLE_EQ(param(l.options, "sigma-s"), std::clamp(1.75 * l.estimate.noise_level, 0.35, 1.0));
  // From it on: the RHM setting the method level ranks first, the same one auto's own trial
  // (SURE criterion, ASO pinned or not) ranks first, option for option.
  const TriMesh m = noisy(cad_part(12), 0.6);
  SelectOptions pinned;
  pinned.methods = SelectMethods::Aso;  // as the CLI's --method: RHM's trial overrides it
  const AutoChoice r = choose_options(m.V, m.F, "rhm", pinned);
  ASSERT_GE(r.estimate.noise_level, 0.25);
  ASSERT_GE(r.selection.rhm_chosen, 0) << r.reason;
  const SelectCandidate& won = r.selection.candidates.at(static_cast<size_t>(r.selection.rhm_chosen));
  ASSERT_TRUE(std::holds_alternative<RhmOptions>(won.options));
  for (const SelectCandidate& t : r.selection.candidates)
    if (std::holds_alternative<RhmOptions>(t.options)) EXPECT_GE(t.method_score, won.method_score);
  for (const ParameterInfo& p : method_info("rhm").parameters)
    if (p.name != "unfold")
      EXPECT_EQ(get_parameter(r.options, p.name), get_parameter(won.options, p.name)) << p.name;
  EXPECT_NE(r.reason.find("-> " + won.label + "; unfold " + auto_unfold(r)), std::string::npos)
      << r.reason;
  const AutoChoice a = choose_options(m.V, m.F, "aso");
  ASSERT_GE(a.selection.rhm_chosen, 0) << a.reason;
  EXPECT_EQ(a.selection.candidates.at(static_cast<size_t>(a.selection.rhm_chosen)).label, won.label);
}

TEST(ChooseOptions, BnfLocalTakesTheSettingTheTrialRanksFirst) {
  // `--method bnf-local` under auto: the trial ranks its 5 x 4 grid (sigma-s x iterations) by the
  // re-noise score against ASO's five results, and the result is the first best, option for
  // option (the fold repair added); the rule alone is what the estimate-only overload gives.
  const TriMesh m = noisy(cad_part(12), 0.3);
  const AutoChoice c = choose_options(m.V, m.F, "bnf-local");
  const Selection& s = c.selection;
  ASSERT_GT(s.patches, 0) << c.reason;
  ASSERT_EQ(s.first_stage, 5);
  ASSERT_EQ(s.candidates.size(), 5u + 20u);
  ASSERT_GE(s.chosen, s.first_stage);
  const SelectCandidate& won = s.candidates.at(static_cast<size_t>(s.chosen));
  for (size_t i = 5; i < s.candidates.size(); ++i) {
    const SelectCandidate& t = s.candidates[i];
    ASSERT_EQ(method_name(t.options), "bnf-local");
    EXPECT_EQ(t.method_renoise.size(), 5u);
    EXPECT_GT(t.method_score, 0);
    if (i < static_cast<size_t>(s.chosen)) EXPECT_GT(t.method_score, won.method_score) << t.label;
    else EXPECT_GE(t.method_score, won.method_score) << t.label;
  }
  for (const ParameterInfo& p : method_info("bnf-local").parameters)
    if (p.name != "unfold")
      EXPECT_EQ(get_parameter(c.options, p.name), get_parameter(won.options, p.name)) << p.name;
  EXPECT_NE(c.reason.find("20 settings of bnf-local tried"), std::string::npos) << c.reason;
  EXPECT_NE(c.reason.find("-> " + won.label + "; unfold " + auto_unfold(c)), std::string::npos)
      << c.reason;
  // Deterministic: the same call ranks the same way.
  const AutoChoice again = choose_options(m.V, m.F, "bnf-local");
  EXPECT_EQ(again.selection.chosen, s.chosen);
  EXPECT_EQ(again.reason, c.reason);
}

TEST(ChooseOptions, TvTakesTheAlphaTheTrialRanksFirst) {
  // `--method tv`: alpha 1-16 at TV's 70 iterations, ranked the same way.
  const TriMesh m = noisy(cad_part(12), 0.4);
  const AutoChoice c = choose_options(m.V, m.F, "tv");
  ASSERT_GT(c.selection.patches, 0) << c.reason;
  ASSERT_EQ(c.selection.candidates.size(), 5u + 5u);
  ASSERT_GE(c.selection.chosen, 5);
  const double alpha = param(c.options, "alpha");
  EXPECT_TRUE(alpha == 1 || alpha == 2 || alpha == 4 || alpha == 8 || alpha == 16) << alpha;
  EXPECT_EQ(param(c.options, "iterations"), 70.0);
  EXPECT_EQ(alpha, param(c.selection.candidates.at(static_cast<size_t>(c.selection.chosen)).options,
                         "alpha"));
  EXPECT_NE(c.reason.find("5 settings of tv tried"), std::string::npos) << c.reason;
}

TEST(SelectMethodSettings, RanksASettingThatRemovesNoiseAboveOneThatDoesNot) {
  const TriMesh m = noisy(cad_part(12), 0.4);
  const MeshEstimate e = estimate(m.V, m.F);
  SelectCandidate idle, good;
  BnfLocalOptions b;
  b.iterations = 1;
  b.sigma_s = 0.05;  // keeps the noisy normals: nearly no smoothing
  b.vertex.iterations = 1;
  idle.label = "idle";
  idle.options = b;
  good.label = "good";
  good.options = BnfLocalOptions{};
  const AsoOptions rule = std::get<AsoOptions>(choose_options(e, "aso").options);
  for (const auto& settings : {std::vector{idle, good}, std::vector{good, idle}}) {
    const Selection s = select_method_settings(m.V, m.F, e, rule, settings);
    ASSERT_GT(s.patches, 0);
    EXPECT_EQ(s.candidates.at(static_cast<size_t>(s.chosen)).label, "good");
    EXPECT_EQ(s.rhm_chosen, -1);
  }
  EXPECT_THROW(select_method_settings(m.V, m.F, e, rule, {}), InvalidParameterError);
  SelectOptions none;
  none.patches = 0;  // nothing tried: chosen stays 0, the rule
  const Selection n = select_method_settings(m.V, m.F, e, rule, {good}, none);
  EXPECT_EQ(n.patches, 0);
  EXPECT_EQ(n.chosen, 0);
}

TEST(ChooseOptions, TangentialNoiseGetsALongerVertexStage) {
  // Zhang et al.'s vertex stage (ASO's, and bnf-global's under auto) runs 100 iterations where the
  // estimate reads random-direction noise; noise along the normals keeps 30, and the methods
  // with other vertex stages keep theirs.
  MeshEstimate e = estimate_of(0.2, 0.05);
  const auto iterations = [](const MethodOptions& o) {
    return std::get<double>(get_parameter(o, "vertex-iterations"));
  };
  EXPECT_EQ(iterations(choose_options(e, "aso").options), 30.0);
  e.tangential_share = 1;
  e.tail_ratio = 5;  // impulsive: heavier tails than random directions give
  EXPECT_EQ(iterations(choose_options(e, "aso").options), 30.0);
  e.tangential_share = 0.9;
  e.tail_ratio = 0.9;
  e.noise_level = 0.05;  // low noise: the longer stage lost there
  EXPECT_EQ(iterations(choose_options(e, "aso").options), 30.0);
  e.noise_level = 0.2;
  const AutoChoice a = choose_options(e, "aso");
  EXPECT_EQ(iterations(a.options), 100.0);
  EXPECT_NE(a.reason.find("tangential noise (share 0.9): vertex-iterations 100"), std::string::npos)
      << a.reason;
  for (const char* method : {"rhm", "tv", "bnf-local", "bnf-global"})  // Sun's steps, as before
    EXPECT_EQ(get_parameter(choose_options(e, method).options, "vertex-iterations"),
              get_parameter(choose_options(estimate_of(0.2, 0.05), method).options,
                            "vertex-iterations")) << method;
  // On a mesh: random-direction noise reads a share above the threshold.
  TriMesh m = cad_part(12);
  NoiseOptions o;
  o.level = 0.3;
  o.direction = NoiseDirection::Random;
  m.V = add_noise(m.V, m.F, o);
  const AutoChoice r = choose_options(m.V, m.F, "aso");
  ASSERT_GT(r.estimate.tangential_share, 0.5);
  if (std::holds_alternative<AsoOptions>(r.options) || std::holds_alternative<BnfGlobalOptions>(r.options))
    EXPECT_EQ(iterations(r.options), 100.0) << r.reason;
}

TEST(ChooseOptions, FoldRepairOfTheInputOnlyUnderTangentialNoise) {
  // Folds of an input with noise along the normals are mostly the surface's own: auto repairs
  // only those its method made (`new`); under random-direction noise the input's too (`both`).
  MeshEstimate e = estimate_of(0.2, 0.05);
  for (const char* method : {"aso", "rhm", "l0", "bnf-global"}) {
    const AutoChoice c = choose_options(e, method);
    EXPECT_EQ(get_parameter(c.options, "unfold"), ParameterValue(std::string("new"))) << method;
    EXPECT_NE(c.reason.find("; unfold new"), std::string::npos) << c.reason;
  }
  e.tangential_share = 0.9;
  e.tail_ratio = 0.9;
  const AutoChoice t = choose_options(e, "aso");
  EXPECT_EQ(get_parameter(t.options, "unfold"), ParameterValue(std::string("both")));
  EXPECT_NE(t.reason.find("; unfold both"), std::string::npos) << t.reason;
  e.tail_ratio = 5;  // impulsive noise reads a share of 1 too: not tangential
  EXPECT_EQ(get_parameter(choose_options(e, "aso").options, "unfold"),
            ParameterValue(std::string("new")));
}

TEST(ChooseOptions, AMeshTooSmallToMeasureGetsTheDefaults) {
  // A tetrahedron: no vertex has five neighbours, so there is no estimate.
  TriMesh t;
  t.V.resize(4, 3);
  t.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  t.F.resize(4, 3);
  t.F << 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2;
  for (const char* method : {"aso", "l0", "bnf-local", "tv"}) {
    const AutoChoice c = choose_options(t.V, t.F, method);
    EXPECT_EQ(c.estimate.samples, 0);
    const MethodOptions d = method_defaults(method);
    for (const ParameterInfo& p : method_info(method).parameters)
      if (p.name != "unfold")
        EXPECT_TRUE(get_parameter(c.options, p.name) == get_parameter(d, p.name)) << method << " " << p.name;
    EXPECT_EQ(get_parameter(c.options, "unfold"), ParameterValue(std::string("new")));
    EXPECT_NE(c.reason.find("no noise estimate"), std::string::npos) << c.reason;
    EXPECT_EQ(c.selection.patches, 0);  // nothing tried either
    EXPECT_NO_THROW(denoise(t, c.options));
  }
  TriMesh bad = t;
  bad.F(0, 0) = 7;
  EXPECT_THROW(choose_options(bad.V, bad.F, "aso"), InvalidMeshError);
}

TEST(ChooseOptions, EveryMethodGetsValidOptionsOfItsOwnKind) {
  for (const MethodInfo& m : methods())
    for (const double level : {0.0, 0.01, 0.2, 0.8, 5.0})
      for (const double score : {0.0, 0.05, 0.5}) {
        const AutoChoice c = choose_options(estimate_of(level, score), m.name);
        EXPECT_EQ(method_name(c.options), m.name);
        EXPECT_NO_THROW(validate(c.options)) << m.name << " " << level << " " << score;
        EXPECT_FALSE(c.reason.empty());
      }
}

TEST(ChooseOptions, NoisierInputsGetLessFidelityAndMoreL0Smoothing) {
  // The fitted rules are monotone in the noise level where the corpus says so: ASO's fidelity
  // weight falls, L0's lambda grows.
  double prev_alpha = 1e300, prev_lambda = 0;
  for (const double level : {0.05, 0.1, 0.2, 0.4, 0.8}) {
    const double alpha = param(choose_options(estimate_of(level, 0.05), "aso").options, "alpha");
    const double lambda = param(choose_options(estimate_of(level, 0.05), "l0").options, "lambda");
    EXPECT_LE(alpha, prev_alpha) << level;
    EXPECT_GE(lambda, prev_lambda) << level;
    prev_alpha = alpha;
    prev_lambda = lambda;
  }
  EXPECT_LT(prev_alpha, param(choose_options(estimate_of(0.05, 0.05), "aso").options, "alpha"));
}

TEST(ChooseOptions, UnknownMethodThrowsBeforeEstimating) {
  const TriMesh m = cube(2);
  EXPECT_THROW(choose_options(m.V, m.F, "gnf"), InvalidParameterError);
  EXPECT_THROW(choose_options(estimate_of(0.2, 0.1), "gnf"), InvalidParameterError);
}

TEST(ChooseOptions, AsoAutoStaysBetweenThePresetsOnACadShape) {
  // cad_part at another resolution than the corpus's (20). On this coarse part (1990 faces,
  // tried whole) the trial keeps the rule's choice at 0.2 and takes the rule's alpha with sigma
  // 3 at 0.5, 1.7x and 1.26x the better preset (cad): the stand-in, the rule's result, carries
  // the rule's rounded edges, and sharper candidates are scored against them
  // (docs/methods/auto.md, where the trial fails). This guards what is reached: well below the
  // wrong preset and within 2x of the right one.
  const TriMesh clean = cad_part(16);
  for (const double level : {0.2, 0.5}) {
    const TriMesh in = noisy(clean, level, 3);
    const double a = msae_with(in, clean, choose_options(in.V, in.F, "aso").options);
    const double cad = msae_with(in, clean, method_defaults("aso", "cad"));
    const double smooth = msae_with(in, clean, method_defaults("aso", "smooth"));
    EXPECT_LE(a, 2.0 * std::min(cad, smooth)) << level << ": cad " << cad << " smooth " << smooth;
    EXPECT_LE(a, 0.6 * std::max(cad, smooth)) << level << ": cad " << cad << " smooth " << smooth;
  }
}

TEST(ChooseOptions, L0AutoRemovesMostOfTheNoise) {
  // The default lambda (the paper's 0.02) leaves most of the noise at level 0.3; auto must
  // remove at least 80 % of the input's MSAE (5x), as on fandisk-0.3.
  const TriMesh clean = cad_part(12);
  const TriMesh in = noisy(clean, 0.3, 2);
  const double before = normal_error(in.V, clean.V, clean.F).msae;
  const double after = msae_with(in, clean, choose_options(in.V, in.F, "l0").options);
  EXPECT_LT(after, before / 5) << before << " -> " << after;
}

TEST(ChooseOptions, ImpulsiveInputsUseTheRmsLevel) {
  // 10 % of the vertices moved by level 1: the rule and the trial take the RMS level (capped at
  // 2 x noise_level), and the reason says so; AutoChoice::estimate stays the measurement.
  NoiseOptions o;
  o.level = 1.0;
  o.fraction = 0.1;
  o.seed = 2;
  const TriMesh clean = cad_part(40);
  const TriMesh m{add_noise(clean.V, clean.F, o), clean.F};
  const MeshEstimate e = estimate(m.V, m.F);
  ASSERT_GT(e.outlier_share, 1e-3);
  ASSERT_GT(e.rms_level, 1.2 * e.noise_level);
  const AutoChoice l = choose_options(m.V, m.F, "l0");
  EXPECT_EQ(l.estimate.noise_level, e.noise_level);
  MeshEstimate used = e;
  used.noise_level = std::min(e.rms_level, 2 * e.noise_level);
  EXPECT_EQ(param(l.options, "lambda"), param(choose_options(used, "l0").options, "lambda"));
  EXPECT_NE(l.reason.find("impulsive"), std::string::npos) << l.reason;
  // Gaussian noise: no outliers, the plain path.
  const TriMesh g = noisy(clean, 0.3, 2);
  const AutoChoice n = choose_options(g.V, g.F, "l0");
  EXPECT_EQ(n.reason, choose_options(estimate(g.V, g.F), "l0").reason);
  EXPECT_EQ(n.reason.find("impulsive"), std::string::npos) << n.reason;
}
