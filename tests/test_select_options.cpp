#include "meshdenoise/select_options.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "meshdenoise/choose_options.h"
#include "meshdenoise/denoise.h"
#include "meshdenoise/topology.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/shapes.h"
#include "../src/select_margin.h"

using namespace meshdenoise;

namespace {

TriMesh noisy(const TriMesh& m, double level, std::uint64_t seed) {
  NoiseOptions o;
  o.level = level;
  o.seed = seed;
  return {add_noise(m.V, m.F, o), m.F};
}

// A smooth organic-like shape: a sphere with bumps of a few edge lengths' width everywhere
// (radius 1 + 0.08 sin 5x sin 5y sin 5z), no sharp feature.
TriMesh bumpy_sphere(int subdivisions) {
  TriMesh m = icosphere(subdivisions);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    const Eigen::RowVector3d p = m.V.row(i);
    m.V.row(i) = p * (1 + 0.04 * std::sin(12 * p.x()) * std::sin(12 * p.y()) * std::sin(12 * p.z()));
  }
  return m;
}

const AsoOptions& aso(const Selection& s, size_t i) {
  return std::get<AsoOptions>(s.candidates.at(i).options);
}

const SelectCandidate& chosen(const Selection& s) {
  return s.candidates.at(static_cast<size_t>(s.chosen));
}

double msae_with(const TriMesh& in, const TriMesh& clean, const AsoOptions& o) {
  return normal_error(denoise(in, o).V, clean.V, clean.F).msae;
}

}  // namespace

TEST(SelectOptions, ACadShapeGetsASmallSigmaAndASmoothShapeALargeOne) {
  // cad_part at a resolution outside the corpus (20), and a bumpy sphere, where the rule's
  // sigma (0.8-1.1) is a compromise: the trial must leave it for the regime of the shape and land
  // within 5 % of the better preset. (On the bumpy sphere at noise 0.2-0.3 the trial misses:
  // the stand-in, the rule's result, has lost the bumps, and preset smooth's higher fidelity
  // counts against it; docs/methods/auto.md.)
  struct Case {
    TriMesh clean;
    double level;
    bool cad;
  };
  const Case cases[] = {{cad_part(24), 0.3, true}, {bumpy_sphere(4), 0.15, false}};
  SelectOptions aso_only;  // the ASO stage; the method level is tested below
  aso_only.methods = SelectMethods::Aso;
  for (const Case& c : cases) {
    const TriMesh in = noisy(c.clean, c.level, 5);
    const AutoChoice a = choose_options(in.V, in.F, "aso", aso_only);
    ASSERT_GT(a.selection.patches, 0) << a.reason;
    const auto& o = std::get<AsoOptions>(chosen(a.selection).options);
    EXPECT_EQ(std::get<AsoOptions>(a.options).sigma, o.sigma);
    if (c.cad) EXPECT_LE(o.sigma, 0.8) << a.reason;
    else EXPECT_GE(o.sigma, 1.3) << a.reason;
    const double got = msae_with(in, c.clean, o);
    const double best = std::min(msae_with(in, c.clean, AsoOptions::preset("cad")),
                                 msae_with(in, c.clean, AsoOptions::preset("smooth")));
    // 1.05 x on the smooth shape; 1.5 x on the part, whose result at noise 0.3 has two states
    // (MSAE 0.0026 or 0.0038-0.0039 at alpha 3.4-4, sigma 0.7) between which any perturbation,
    // even the CG accuracy, moves it (docs/methods/aso.md, "Solver accuracy").
    EXPECT_LE(got, (c.cad ? 1.5 : 1.05) * best) << a.reason;
    EXPECT_NE(a.reason.find("-> " + chosen(a.selection).label), std::string::npos) << a.reason;
  }
}

TEST(SelectOptions, DeterministicAndBoundedByThePatches) {
  const TriMesh in = noisy(cad_part(30), 0.25, 2);  // 6.8K faces: three patches of 1000
  const MeshEstimate e = estimate(in.V, in.F);
  const AsoOptions rule = std::get<AsoOptions>(choose_options(e, "aso").options);
  SelectOptions o;
  o.patch_faces = 1000;
  const Selection a = select_aso_options(in.V, in.F, e, rule, o);
  const Selection b = select_aso_options(in.V, in.F, e, rule, o);
  ASSERT_EQ(a.patches, 3);
  EXPECT_LE(a.faces, 3 * 1000);
  EXPECT_GE(a.faces, 3 * 500);
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  EXPECT_EQ(a.chosen, b.chosen);
  for (size_t i = 0; i < a.candidates.size(); ++i) {
    EXPECT_EQ(a.candidates[i].score, b.candidates[i].score);  // bitwise
    // ASO's five and RHM's are re-noised (the quadratic norm's only judged by SURE).
    if (i < 5 || std::holds_alternative<RhmOptions>(a.candidates[i].options))
      EXPECT_GT(a.candidates[i].renoise_msae, 0);
  }
  // The candidates: the rule, its alpha with each preset's sigma, the presets.
  EXPECT_EQ(aso(a, 0).alpha, rule.alpha);
  EXPECT_EQ(aso(a, 0).sigma, rule.sigma);
  EXPECT_EQ(aso(a, 1).alpha, rule.alpha);
  EXPECT_EQ(aso(a, 1).sigma, AsoOptions::preset("cad").sigma);
  EXPECT_EQ(aso(a, 2).sigma, AsoOptions::preset("smooth").sigma);
  EXPECT_EQ(aso(a, 4).penalty, AsoOptions::preset("smooth").penalty);
  // With the topology at hand (auto's one build for the estimate and the patches): the same.
  const Topology topo = build_topology(in.F, static_cast<int>(in.V.rows()));
  EXPECT_EQ(estimate(in.V, in.F, topo).noise_level, e.noise_level);  // bitwise
  const Selection t = select_aso_options(in.V, in.F, topo, e, rule, o);
  ASSERT_EQ(t.candidates.size(), a.candidates.size());
  EXPECT_EQ(t.chosen, a.chosen);
  EXPECT_EQ(t.faces, a.faces);
  for (size_t i = 0; i < a.candidates.size(); ++i)
    EXPECT_EQ(t.candidates[i].score, a.candidates[i].score);  // bitwise
  const Topology other = build_topology(cad_part(10).F, static_cast<int>(cad_part(10).V.rows()));
  EXPECT_THROW(select_aso_options(in.V, in.F, other, e, rule, o), InvalidParameterError);
  EXPECT_THROW(estimate(in.V, in.F, other), InvalidParameterError);
  // Another seed re-noises differently (the scores move), the same mesh gives the same patches.
  o.seed = 7;
  const Selection c = select_aso_options(in.V, in.F, e, rule, o);
  EXPECT_EQ(c.faces, a.faces);
  EXPECT_NE(c.candidates[0].renoise_msae, a.candidates[0].renoise_msae);
}

TEST(SelectOptions, OffOrNothingToTryKeepsTheRule) {
  const TriMesh in = noisy(cad_part(12), 0.3, 1);
  SelectOptions off;
  off.patches = 0;
  const AutoChoice a = choose_options(in.V, in.F, "aso", off);
  const AutoChoice r = choose_options(estimate(in.V, in.F), "aso");
  EXPECT_EQ(a.selection.patches, 0);
  EXPECT_EQ(std::get<AsoOptions>(a.options).alpha, std::get<AsoOptions>(r.options).alpha);
  EXPECT_EQ(std::get<AsoOptions>(a.options).sigma, std::get<AsoOptions>(r.options).sigma);
  EXPECT_NE(a.reason.find("nothing tried"), std::string::npos) << a.reason;
  // Ten separate cubes of 12 faces: a patch of 100 faces stops at 12 and is dropped.
  const TriMesh one = cube(1);
  TriMesh many;
  many.V.resize(10 * one.V.rows(), 3);
  many.F.resize(10 * one.F.rows(), 3);
  for (int k = 0; k < 10; ++k) {
    many.V.middleRows(k * one.V.rows(), one.V.rows()) = one.V;
    many.V.middleRows(k * one.V.rows(), one.V.rows()).col(0).array() += 3.0 * k;
    many.F.middleRows(k * one.F.rows(), one.F.rows()) =
        (one.F.array() + static_cast<int>(k * one.V.rows())).matrix();
  }
  MeshEstimate e;
  e.noise_level = 0.1;
  e.samples = 10;
  SelectOptions small;
  small.patches = 1;
  small.patch_faces = 100;
  EXPECT_EQ(select_aso_options(many.V, many.F, e, AsoOptions{}, small).patches, 0);
  small.patch_faces = 120;  // the whole mesh is one patch
  EXPECT_EQ(select_aso_options(many.V, many.F, e, AsoOptions{}, small).patches, 1);
  e.samples = 0;  // no estimate: nothing to re-noise with
  EXPECT_EQ(select_aso_options(many.V, many.F, e, AsoOptions{}, small).patches, 0);
}

TEST(SelectOptions, AMeshThatReadsCleanIsStillTried) {
  // noise_level 0 (all of the residual read as detail, estimate.h): the trial re-noises at a
  // floor instead of leaving the rule's values untried; on a clean CAD shape ASO keeps it.
  const TriMesh clean = cube(12);
  MeshEstimate e = estimate(clean.V, clean.F);
  e.noise_level = 0;
  const AsoOptions rule = std::get<AsoOptions>(choose_options(e, "aso").options);
  const Selection s = select_aso_options(clean.V, clean.F, e, rule, SelectOptions{});
  EXPECT_GT(s.patches, 0);
  for (const SelectCandidate& c : s.candidates) EXPECT_GT(c.renoise_msae, 0) << c.label;
  EXPECT_LT(normal_error(denoise(clean, chosen(s).options).V, clean.V, clean.F).msae, 1e-6);
}

TEST(SelectOptions, BadOptionsAndMeshesThrow) {
  const TriMesh m = cube(2);
  MeshEstimate e;
  e.noise_level = 0.1;
  e.samples = 10;
  SelectOptions o;
  o.patch_faces = 10;
  EXPECT_THROW(select_aso_options(m.V, m.F, e, AsoOptions{}, o), InvalidParameterError);
  EXPECT_THROW(choose_options(m.V, m.F, "aso", o), InvalidParameterError);
  o = SelectOptions{};
  o.correlation_weight = -1;
  EXPECT_THROW(select_aso_options(m.V, m.F, e, AsoOptions{}, o), InvalidParameterError);
  TriMesh bad = m;
  bad.F(0, 0) = 99;
  EXPECT_THROW(select_aso_options(bad.V, bad.F, e, AsoOptions{}, {}), InvalidMeshError);
}

TEST(SelectOptions, StandInsCombineAsRatiosToTheirBest) {
  const TriMesh in = noisy(cad_part(10), 0.3, 4);
  const MeshEstimate e = estimate(in.V, in.F);
  const AsoOptions rule = std::get<AsoOptions>(choose_options(e, "aso").options);
  SelectOptions o;
  o.correlation_weight = 0;
  o.methods = SelectMethods::Aso;
  const Selection one = select_aso_options(in.V, in.F, e, rule, o);
  o.stand_in = SelectStandIn::RuleAndSmooth;
  const Selection two = select_aso_options(in.V, in.F, e, rule, o);
  o.stand_in = SelectStandIn::Every;
  const Selection all = select_aso_options(in.V, in.F, e, rule, o);
  EXPECT_EQ(one.stand_ins, (std::vector<int>{0}));
  EXPECT_EQ(two.stand_ins, (std::vector<int>{0, 4}));
  EXPECT_EQ(all.stand_ins, (std::vector<int>{0, 1, 2, 3, 4}));
  double best1 = 1e300, best2a = 1e300, best2b = 1e300;
  for (size_t i = 0; i < one.candidates.size(); ++i) {
    // The rule's stand-in gives the same numbers whatever else is computed.
    EXPECT_EQ(one.candidates[i].renoise_msae, two.candidates[i].renoise.at(0));
    EXPECT_EQ(one.candidates[i].renoise_msae, all.candidates[i].renoise.at(0));
    EXPECT_EQ(two.candidates[i].renoise.at(1), all.candidates[i].renoise.at(4));
    best1 = std::min(best1, one.candidates[i].renoise_msae);
    best2a = std::min(best2a, two.candidates[i].renoise[0]);
    best2b = std::min(best2b, two.candidates[i].renoise[1]);
  }
  for (size_t i = 0; i < one.candidates.size(); ++i) {
    EXPECT_NEAR(one.candidates[i].score, one.candidates[i].renoise_msae / best1, 1e-12);
    const SelectCandidate& c = two.candidates[i];
    EXPECT_NEAR(c.score, std::sqrt(c.renoise[0] / best2a * (c.renoise[1] / best2b)), 1e-12);
  }
  EXPECT_EQ(one.candidates[static_cast<size_t>(one.chosen)].score, 1.0);  // its own best
}

TEST(SelectOptions, MethodLevelSwitchesToRhmOnFlatFacesWhereItWins) {
  // A cube of flat faces and sharp edges at noise 0.4 is RHM's case: its Tukey weight at
  // sigma-s 0.7-1 averages the noise of each flat face away and keeps the edges. (With the
  // re-noise criterion the method level also switched where it should not: a bumpy sphere at
  // noise 0.35 got RHM at 1.4x ASO's MSAE; SURE takes the low-pass there, test below.)
  const TriMesh clean = cube(24);
  const TriMesh in = noisy(clean, 0.4, 3);
  const AutoChoice a = choose_options(in.V, in.F, "aso");
  const Selection& s = a.selection;
  ASSERT_GT(s.patches, 0) << a.reason;
  ASSERT_EQ(s.candidates.size(), 11u);  // ASO's five, the quadratic norm's two, RHM's three, bnf-global
  EXPECT_TRUE(std::holds_alternative<RhmOptions>(a.options)) << a.reason;
  EXPECT_TRUE(std::holds_alternative<RhmOptions>(chosen(s).options)) << a.reason;
  const SelectCandidate& aso_won = s.candidates.at(static_cast<size_t>(s.aso_chosen));
  EXPECT_TRUE(std::holds_alternative<AsoOptions>(aso_won.options));
  // RHM's settings, and only they, have a re-noise score at the method level; the RHM setting
  // chosen has the smallest of them.
  for (size_t i = 0; i < s.candidates.size(); ++i) {
    const bool rhm = std::holds_alternative<RhmOptions>(s.candidates[i].options);
    const bool scored = rhm;  // ASO's winner is not re-noised under the SURE criterion
    EXPECT_EQ(s.candidates[i].method_renoise.size(), scored ? 5u : 0u);
    if (rhm) EXPECT_GE(s.candidates[i].method_score, chosen(s).method_score);
  }
  // The switch pays on the ground truth, and the reason names it.
  const double got = normal_error(denoise(in, a.options).V, clean.V, clean.F).msae;
  const double aso = normal_error(denoise(in, aso_won.options).V, clean.V, clean.F).msae;
  EXPECT_LT(got, 0.8 * aso) << a.reason;
  EXPECT_NE(a.reason.find("-> " + chosen(s).label + " (method rhm instead of aso"),
            std::string::npos) << a.reason;
}

TEST(SelectOptions, SureMethodLevelTakesTheLowPassOnABumpySphereAndRhmOnACube) {
  // SURE needs no stand-in, so low-pass results are not scored against the L1 results' facets:
  // the bumpy sphere at noise 0.35 gets a low-pass (bnf-global; the quadratic norm at alpha 1
  // before bnf-global's SURE weight), where the re-noise score takes a sharper result; the cube
  // keeps RHM (rhm-wide, as the re-noise score), the one SURE compares with the others.
  const SelectOptions sure;  // the default
  SelectOptions renoise;
  renoise.criterion = SelectCriterion::Renoise;
  struct Case {
    TriMesh clean;
    double level;
    std::uint64_t seed;
    bool smooth;
  };
  const Case cases[] = {{bumpy_sphere(4), 0.35, 1, true}, {cube(24), 0.4, 3, false}};
  for (const Case& c : cases) {
    const TriMesh in = noisy(c.clean, c.level, c.seed);
    const AutoChoice a = choose_options(in.V, in.F, "aso", sure);
    const Selection& s = a.selection;
    ASSERT_GT(s.patches, 0) << a.reason;
    ASSERT_EQ(s.candidates.size(), 11u);  // ASO's five, two quadratic, RHM's three, bnf-global
    ASSERT_TRUE(std::holds_alternative<BnfGlobalOptions>(s.candidates[10].options));
    const auto msae = [&](const MethodOptions& o) {
      return normal_error(denoise(in, o).V, c.clean.V, c.clean.F).msae;
    };
    const AsoOptions* x = std::get_if<AsoOptions>(&a.options);
    if (c.smooth) {
      // A low-pass of the normals: ASO's quadratic norm or bnf-global. Measured: bnf-global, its
      // SURE 0.166 x 0.85 against the quadratic norm's 0.141, MSAE 34.5e-3 against 29.3e-3 and
      // the re-noise criterion's 37.6e-3 (the weight's one loss here, docs/methods/auto.md).
      ASSERT_TRUE((x && x->norm == RegularizerNorm::Quadratic) ||
                  std::holds_alternative<BnfGlobalOptions>(a.options)) << a.reason;
      const AutoChoice r = choose_options(in.V, in.F, "aso", renoise);
      const double got = msae(a.options), renoise = msae(r.options);
      EXPECT_LT(got, 0.95 * renoise) << got << " " << renoise << "\n" << a.reason;
      // The sphere is one patch, the whole mesh: SURE estimates the chosen result's true squared
      // position error (the trial solves ASO's N-steps to 1e-6, cg_tolerance 0).
      ASSERT_EQ(s.faces, in.F.rows());
      MethodOptions trial = a.options;
      if (AsoOptions* t = std::get_if<AsoOptions>(&trial)) t->cg_tolerance = 0;
      const Vertices f = denoise(in, trial).V;
      const double sd = a.estimate.noise_level * a.estimate.mean_edge_length;
      const double truth = (f - c.clean.V).squaredNorm() / (static_cast<double>(f.rows()) * sd * sd);
      EXPECT_NEAR(chosen(s).sure, truth, 0.1) << truth;
    } else {
      EXPECT_TRUE(std::holds_alternative<RhmOptions>(a.options)) << a.reason;
    }
    // SURE's contenders (ASO's winner, the quadratic norm's, RHM's first by the re-noise score,
    // bnf-global) carry one in a plausible range, the rest none.
    size_t best_rhm = 7;
    for (size_t i = 8; i < 10; ++i)
      if (s.candidates[i].method_score < s.candidates[best_rhm].method_score) best_rhm = i;
    EXPECT_EQ(static_cast<int>(best_rhm), s.rhm_chosen);
    for (size_t i = 0; i < s.candidates.size(); ++i) {
      const bool contender = (i >= 5 && i < 7) || i == best_rhm || i == 10 ||
                             static_cast<int>(i) == s.aso_chosen;
      EXPECT_EQ(s.candidates[i].sure_contender, contender) << s.candidates[i].label;
      if (!contender) EXPECT_EQ(s.candidates[i].sure, 0.0);
      if (contender) EXPECT_GT(s.candidates[i].sure, -0.5) << s.candidates[i].label;
      if (contender) EXPECT_LT(s.candidates[i].sure, 1.5) << s.candidates[i].label;
      // The smallest as judged: bnf-global's SURE x its weight.
      const auto judged = [&](size_t k) {
        const bool bnf = std::holds_alternative<BnfGlobalOptions>(s.candidates[k].options);
        return s.candidates[k].sure * (bnf ? sure.bnf_sure_weight : 1.0);
      };
      if (contender) EXPECT_GE(judged(i), judged(static_cast<size_t>(s.chosen)));
    }
    EXPECT_NE(a.reason.find("SURE of the vertex positions"), std::string::npos) << a.reason;
  }
  SelectOptions bad = sure;
  bad.rhm_margin = 1.25;
  EXPECT_THROW(bad.validate(), InvalidParameterError);
}

TEST(SelectOptions, BnfGlobalsSureWeightOnlyScalesItsComparison) {
  // The cube at noise 0.4 (RHM wins by SURE): the weight on bnf-global's SURE leaves every
  // estimate as it was and picks the smallest of them with bnf-global's scaled: just below the
  // ratio of the two it hands the choice to bnf-global, just above it does not.
  const TriMesh in = noisy(cube(24), 0.4, 3);
  SelectOptions o;
  o.patch_faces = 600;  // small patches: a fast test
  o.bnf_sure_weight = 1;
  const Selection one = choose_options(in.V, in.F, "aso", o).selection;
  ASSERT_EQ(one.candidates.size(), 11u);
  const size_t bnf = 10;
  ASSERT_TRUE(std::holds_alternative<BnfGlobalOptions>(one.candidates[bnf].options));
  ASSERT_TRUE(one.candidates[bnf].sure_contender);
  ASSERT_NE(one.chosen, static_cast<int>(bnf));
  const double other = one.candidates[static_cast<size_t>(one.chosen)].sure;
  const double b = one.candidates[bnf].sure;
  ASSERT_GT(other, 0);
  ASSERT_GT(b, other);
  for (const double w : {0.999 * other / b, 1.001 * other / b}) {
    o.bnf_sure_weight = w;
    const AutoChoice a = choose_options(in.V, in.F, "aso", o);
    const Selection& s = a.selection;
    ASSERT_EQ(s.candidates.size(), one.candidates.size());
    for (size_t i = 0; i < s.candidates.size(); ++i) {
      EXPECT_EQ(s.candidates[i].sure, one.candidates[i].sure) << i;  // bit for bit
      EXPECT_EQ(s.candidates[i].sure_contender, one.candidates[i].sure_contender) << i;
    }
    EXPECT_EQ(s.chosen, w * b < other ? static_cast<int>(bnf) : one.chosen) << w;
    EXPECT_NE(a.reason.find("(judged x "), std::string::npos) << a.reason;
  }
  o.bnf_sure_weight = 0;
  EXPECT_THROW(o.validate(), InvalidParameterError);
}

TEST(SelectOptions, MethodLevelIsNotTriedAtLowNoise) {
  const TriMesh in = noisy(cube(24), 0.15, 3);
  const AutoChoice a = choose_options(in.V, in.F, "aso");
  ASSERT_GT(a.selection.patches, 0) << a.reason;
  ASSERT_LT(a.estimate.noise_level, SelectOptions{}.method_min_noise);
  // ASO's five and bnf-global, scored together; on the cube's flat faces and edges ASO wins.
  ASSERT_EQ(a.selection.candidates.size(), 6u);
  const SelectCandidate& g = a.selection.candidates[5];
  EXPECT_TRUE(std::holds_alternative<BnfGlobalOptions>(g.options));
  EXPECT_GT(g.score, chosen(a.selection).score);
  EXPECT_TRUE(std::holds_alternative<AsoOptions>(a.options));
  EXPECT_NE(a.reason.find("method level not tried"), std::string::npos) << a.reason;
  EXPECT_NE(a.reason.find("aso kept"), std::string::npos) << a.reason;
  SelectOptions low;  // the threshold is the only thing that kept RHM out
  low.method_min_noise = 0;
  EXPECT_EQ(choose_options(in.V, in.F, "aso", low).selection.candidates.size(), 11u);
}

TEST(SelectOptions, TheSmoothRegimeAtLowNoiseSwitchesToTheGlobalBilateralFilter) {
  // The bumpy sphere at noise 0.15: the ASO stage picks the smooth regime (test above), and below
  // the method level's floor SURE then puts bnf-global against ASO's winner: bnf-global scores
  // worse on the patches (the re-noise score's stand-ins are ASO's), SURE rates it better, and it
  // does better than ASO's winner there.
  const TriMesh clean = bumpy_sphere(4);
  const TriMesh in = noisy(clean, 0.15, 5);
  const AutoChoice a = choose_options(in.V, in.F, "aso");
  ASSERT_GT(a.selection.patches, 0) << a.reason;
  ASSERT_LT(a.estimate.noise_level, SelectOptions{}.method_min_noise);
  const Selection& s = a.selection;
  ASSERT_EQ(s.candidates.size(), 6u) << a.reason;
  EXPECT_EQ(s.chosen, 5);
  EXPECT_EQ(chosen(s).label, "bnf-global");
  const SelectCandidate& aso_won = s.candidates.at(static_cast<size_t>(s.aso_chosen));
  const std::string& won = aso_won.label;
  EXPECT_TRUE(won == "rule-smooth" || won == "smooth") << a.reason;
  EXPECT_GE(chosen(s).score, aso_won.score);
  // SURE ran for these two only, and decided.
  for (size_t i = 0; i < s.candidates.size(); ++i)
    EXPECT_EQ(s.candidates[i].sure_contender,
              i == 5 || i == static_cast<size_t>(s.aso_chosen)) << i;
  EXPECT_LT(chosen(s).sure, aso_won.sure);
  ASSERT_TRUE(std::holds_alternative<BnfGlobalOptions>(a.options)) << a.reason;
  char lambda[32], sures[96];
  std::snprintf(lambda, sizeof lambda, "%.3g", std::get<BnfGlobalOptions>(a.options).lambda);
  std::snprintf(sures, sizeof sures, "%.3g", aso_won.sure);
  const std::string bnf = "bnf-global: lambda " + std::string(lambda) +
                          ", sigma-s 1, vertex-update zhang, vertex-iterations 30";
  EXPECT_NE(a.reason.find("-> " + won + "; method level not tried (noise level below 0.25): the "
                          "smooth regime by SURE of the vertex positions (Monte-Carlo, per "
                          "vertex, in units of the noise variance): " + won + " ("),
            std::string::npos) << a.reason;
  EXPECT_NE(a.reason.find(std::string(sures) + ", bnf-global (" + bnf + ") "), std::string::npos)
      << a.reason;
  EXPECT_NE(a.reason.find(" -> " + bnf + " (method bnf-global instead of aso)"), std::string::npos)
      << a.reason;
  // Under the re-noise criterion the regime alone switches, with no SURE run.
  SelectOptions renoise;
  renoise.criterion = SelectCriterion::Renoise;
  const AutoChoice r = choose_options(in.V, in.F, "aso", renoise);
  EXPECT_EQ(r.selection.chosen, 5);
  for (const SelectCandidate& c : r.selection.candidates) EXPECT_FALSE(c.sure_contender);
  EXPECT_NE(r.reason.find("the smooth regime runs " + bnf + " (method bnf-global instead of aso)"),
            std::string::npos) << r.reason;
  const double got = normal_error(denoise(in, a.options).V, clean.V, clean.F).msae;
  EXPECT_LT(got, msae_with(in, clean, aso(s, static_cast<size_t>(s.aso_chosen))));
  // Off, or with the method pinned (ASO's stage alone), ASO's winner stays.
  SelectOptions off;
  off.smooth_method = SelectSmooth::Aso;
  const AutoChoice b = choose_options(in.V, in.F, "aso", off);
  EXPECT_EQ(b.selection.candidates.size(), 5u);
  EXPECT_EQ(b.selection.chosen, s.aso_chosen);
  EXPECT_TRUE(std::holds_alternative<AsoOptions>(b.options));
  EXPECT_NE(b.reason.find("method level not tried (noise level below 0.25): aso kept"),
            std::string::npos) << b.reason;
  SelectOptions pinned;
  pinned.methods = SelectMethods::Aso;
  const AutoChoice c = choose_options(in.V, in.F, "aso", pinned);
  EXPECT_EQ(c.selection.candidates.size(), 5u);
  EXPECT_TRUE(std::holds_alternative<AsoOptions>(c.options));
  EXPECT_EQ(c.reason.find("bnf-global"), std::string::npos) << c.reason;
}

TEST(SelectOptions, ThinFacesBringTheFirstOrderOperatorJudgedBySure) {
  // A cube stretched 6 times along z: its side faces are 6 times as long as wide. ASO's
  // second-order operator leaves such faces worse than the input at noise 0.1
  // (docs/methods/aso.md, Known behaviour); below the method level the first-order operator joins
  // the trial, and SURE picks it.
  TriMesh clean = cube(12);
  clean.V.col(2) *= 6.0;
  const TriMesh in = noisy(clean, 0.1, 1);
  const AutoChoice a = choose_options(in.V, in.F, "aso");
  const Selection& s = a.selection;
  ASSERT_GT(s.patches, 0) << a.reason;
  EXPECT_GE(s.thin_share, SelectOptions{}.thin_share);
  ASSERT_EQ(s.candidates.size(), 7u) << a.reason;  // ASO's five, bnf-global, first-order
  const SelectCandidate& first = s.candidates[6];
  EXPECT_EQ(first.label, "first-order");
  ASSERT_TRUE(std::holds_alternative<AsoOptions>(first.options));
  EXPECT_EQ(std::get<AsoOptions>(first.options).regularizer, RegularizerOperator::Gradient);
  EXPECT_EQ(s.chosen, 6) << a.reason;
  for (size_t i = 0; i < s.candidates.size(); ++i)
    EXPECT_EQ(s.candidates[i].sure_contender, i >= 5 || i == static_cast<size_t>(s.aso_chosen));
  for (size_t i : {static_cast<size_t>(s.aso_chosen), size_t{5}})
    EXPECT_LT(first.sure, s.candidates[i].sure) << i;
  EXPECT_NE(a.reason.find("by SURE of the vertex positions"), std::string::npos) << a.reason;
  EXPECT_NE(a.reason.find("-> first-order: alpha 8, sigma 3, operator gradient (aso kept)"),
            std::string::npos) << a.reason;
  const double got = normal_error(denoise(in, a.options).V, clean.V, clean.F).msae;
  const double input = normal_error(in.V, clean.V, clean.F).msae;
  const double aso_won = msae_with(in, clean, aso(s, static_cast<size_t>(s.aso_chosen)));
  EXPECT_LT(got, 0.25 * std::min(input, aso_won)) << got << " " << input << " " << aso_won;
  // Off: the candidates as on a well-shaped mesh.
  SelectOptions off;
  off.thin_share = 1;
  const AutoChoice b = choose_options(in.V, in.F, "aso", off);
  EXPECT_EQ(b.selection.candidates.size(), 6u);
  EXPECT_EQ(b.reason.find("first-order"), std::string::npos) << b.reason;
}

TEST(SelectOptions, BelowTheFloorBnfGlobalWinsWhereItScoresBest) {
  // The bumpy sphere at noise 0.05: ASO's stage picks the rule (the sharp regime), but bnf-global,
  // scored beside it, is better on the patches and on the whole shape.
  const TriMesh clean = bumpy_sphere(4);
  const TriMesh in = noisy(clean, 0.05, 5);
  const AutoChoice a = choose_options(in.V, in.F, "aso");
  const Selection& s = a.selection;
  ASSERT_GT(s.patches, 0) << a.reason;
  ASSERT_EQ(s.candidates.size(), 6u) << a.reason;
  const SelectCandidate& aso_won = s.candidates.at(static_cast<size_t>(s.aso_chosen));
  EXPECT_NE(aso_won.label, "rule-smooth");
  EXPECT_NE(aso_won.label, "smooth");
  ASSERT_EQ(s.chosen, 5) << a.reason;
  EXPECT_LT(chosen(s).score, aso_won.score);
  EXPECT_NE(a.reason.find("-> bnf-global; method level not tried (noise level below 0.25): "
                          "bnf-global: lambda"), std::string::npos) << a.reason;
  const double got = normal_error(denoise(in, a.options).V, clean.V, clean.F).msae;
  EXPECT_LT(got, msae_with(in, clean, aso(s, static_cast<size_t>(s.aso_chosen))));
  // The reason names what differs from bnf-global's defaults, its vertex stage (ASO's) included:
  // its values, set as flags, are the chosen options (lambda and sigma-s to their 3 digits).
  const std::string key = "bnf-global: ";
  ASSERT_NE(a.reason.rfind(key), std::string::npos) << a.reason;
  const size_t b = a.reason.rfind(key) + key.size(), e = a.reason.find(" (method", b);
  ASSERT_NE(e, std::string::npos) << a.reason;
  MethodOptions flags = method_defaults("bnf-global");
  std::stringstream list(a.reason.substr(b, e - b));
  for (std::string item; std::getline(list, item, ',');) {
    item.erase(0, item.find_first_not_of(' '));
    const size_t space = item.find(' ');
    set_parameter_text(flags, item.substr(0, space), item.substr(space + 1));
  }
  const auto& want = std::get<BnfGlobalOptions>(a.options);
  const auto& have = std::get<BnfGlobalOptions>(flags);
  EXPECT_EQ(have.vertex.scheme, VertexUpdateScheme::Zhang2018) << a.reason;
  EXPECT_EQ(have.vertex.scheme, want.vertex.scheme);
  EXPECT_EQ(have.vertex.iterations, want.vertex.iterations);
  EXPECT_EQ(have.vertex.fidelity, want.vertex.fidelity);
  EXPECT_NEAR(have.lambda, want.lambda, 5e-3 * want.lambda);
  EXPECT_NEAR(have.sigma_s, want.sigma_s, 5e-3 * want.sigma_s);
}

TEST(SelectOptions, TheSmoothRegimesFidelityRisesAsTheNoiseFalls) {
  // At noise 0.15 the switch runs lambda 0.05. Nearer clean a fixed 0.05 smooths away more than
  // the noise, so lambda rises as the estimated level falls: the same input (its ASO stage in the
  // smooth regime) read at lower levels, and the input made that much noisier.
  const TriMesh clean = bumpy_sphere(4);
  const TriMesh in = noisy(clean, 0.15, 5);
  MeshEstimate e = estimate(in.V, in.F);
  const AsoOptions rule = std::get<AsoOptions>(choose_options(e, "aso").options);
  double previous_lambda = 0;
  for (const double level : {0.15, 0.05, 0.02}) {
    e.noise_level = level;
    const Selection s = select_aso_options(in.V, in.F, e, rule, SelectOptions{});
    const BnfGlobalOptions* g = std::get_if<BnfGlobalOptions>(&chosen(s).options);
    ASSERT_NE(g, nullptr) << level;
    EXPECT_GE(g->lambda, 0.05);  // the rule's floor
    EXPECT_GT(g->lambda, previous_lambda);
    previous_lambda = g->lambda;
  }
  int compared = 0;
  for (const double level : {0.05, 0.02}) {  // the gain on an input at that level
    const TriMesh low = noisy(clean, level, 5);
    MeshEstimate el = estimate(low.V, low.F);
    el.noise_level = level;
    const Selection s = select_aso_options(low.V, low.F, el, rule, SelectOptions{});
    const BnfGlobalOptions* g = std::get_if<BnfGlobalOptions>(&chosen(s).options);
    if (!g) continue;  // ASO won there: nothing to compare
    ++compared;
    BnfGlobalOptions fixed = *g;
    fixed.lambda = 0.05;
    const double got = normal_error(denoise(low, *g).V, clean.V, clean.F).msae;
    EXPECT_LT(got, normal_error(denoise(low, fixed).V, clean.V, clean.F).msae) << level;
    // Better than the input at 0.05; at 0.02 still above it (the bumps' own detail goes too).
    if (level == 0.05) EXPECT_LT(got, normal_error(low.V, clean.V, clean.F).msae);
  }
  EXPECT_EQ(compared, 2);
}

TEST(SelectOptions, TheSmoothRegimesFidelityRisesWithTheDetail) {
  // At one noise level, the more of the residual the estimate reads as detail (detail_share),
  // the higher bnf-global's lambda (fidelity), up to the rule's cap; no patches: the candidates
  // alone.
  const TriMesh in = noisy(bumpy_sphere(4), 0.2, 5);
  MeshEstimate e = estimate(in.V, in.F);
  const AsoOptions rule = std::get<AsoOptions>(choose_options(e, "aso").options);
  SelectOptions none;
  none.patches = 0;
  e.noise_level = 0.2;  // below the method level, and where the cap binds before lambda's end
  std::vector<double> lambdas;
  for (const double share : {0.0, 0.2, 0.5, 0.9, 1.0}) {
    e.detail_share = share;
    const Selection s = select_aso_options(in.V, in.F, e, rule, none);
    ASSERT_EQ(s.candidates.size(), 6u);
    lambdas.push_back(std::get<BnfGlobalOptions>(s.candidates[5].options).lambda);
  }
  for (size_t k = 1; k < lambdas.size(); ++k) EXPECT_GE(lambdas[k], lambdas[k - 1]) << k;
  EXPECT_GT(lambdas[2], 1.5 * lambdas[0]);
  EXPECT_EQ(lambdas[3], lambdas[4]);  // q capped
  EXPECT_LT(lambdas[4], 0.7);         // not lambda's upper end
}

TEST(SelectOptions, MethodLevelIsDeterministicAndLeavesTheAsoStageAsItWas) {
  const TriMesh in = noisy(cube(16), 0.4, 2);
  const MeshEstimate e = estimate(in.V, in.F);
  const AsoOptions rule = std::get<AsoOptions>(choose_options(e, "aso").options);
  const Selection a = select_aso_options(in.V, in.F, e, rule);
  const Selection b = select_aso_options(in.V, in.F, e, rule);
  SelectOptions aso_only;
  aso_only.methods = SelectMethods::Aso;
  const Selection c = select_aso_options(in.V, in.F, e, rule, aso_only);
  ASSERT_EQ(a.candidates.size(), 11u);
  ASSERT_EQ(c.candidates.size(), 5u);
  EXPECT_EQ(a.chosen, b.chosen);
  EXPECT_EQ(a.aso_chosen, c.chosen);  // stage 1 is the ASO-only selection
  EXPECT_EQ(c.aso_chosen, c.chosen);
  for (size_t i = 0; i < a.candidates.size(); ++i) {
    EXPECT_EQ(a.candidates[i].method_score, b.candidates[i].method_score);  // bitwise
    EXPECT_EQ(a.candidates[i].sure, b.candidates[i].sure);                  // bitwise
    if (i < 5) EXPECT_EQ(a.candidates[i].score, c.candidates[i].score);     // bitwise
  }
  // RHM's sigma-s follows the estimated noise level up to 1, the other two sit at 1.
  // (After the quadratic norm's two.)
  EXPECT_EQ(aso(a, 5).norm, RegularizerNorm::Quadratic);
  EXPECT_EQ(aso(a, 6).alpha, 0.5);
  EXPECT_DOUBLE_EQ(std::get<RhmOptions>(a.candidates[7].options).sigma_s,
                   std::min(1.0, std::max(0.35, 1.75 * e.noise_level)));
  EXPECT_EQ(std::get<RhmOptions>(a.candidates[8].options).sigma_s, 1.0);
  EXPECT_EQ(std::get<RhmOptions>(a.candidates[9].options).radius, 3.0);
  // bnf-global last, at the smooth regime's rule without its floor of 0.05: c (1 + b q) / level
  // reaches down to bnf-global's default lambda; sigma-s 1 and ASO's vertex stage.
  const BnfGlobalOptions& g = std::get<BnfGlobalOptions>(a.candidates[10].options);
  EXPECT_LT(g.lambda, 0.05);
  EXPECT_GE(g.lambda, BnfGlobalOptions{}.lambda);
  EXPECT_EQ(g.sigma_s, 1.0);
  EXPECT_EQ(g.vertex.scheme, AsoOptions::preset("smooth").vertex.scheme);
  EXPECT_EQ(g.vertex.iterations, AsoOptions::preset("smooth").vertex.iterations);
  EXPECT_TRUE(a.candidates[10].sure_contender);
  SelectOptions no_bnf;  // SelectSmooth::Aso leaves it out
  no_bnf.smooth_method = SelectSmooth::Aso;
  EXPECT_EQ(select_aso_options(in.V, in.F, e, rule, no_bnf).candidates.size(), 10u);
}

TEST(SelectOptions, RhmMarginAddsAStepBelowAndJudgesByTheUpperNeighbour) {
  const TriMesh in = noisy(cube(16), 0.4, 2);
  const MeshEstimate e = estimate(in.V, in.F);
  const AsoOptions rule = std::get<AsoOptions>(choose_options(e, "aso").options);
  SelectOptions o;  // the margin is the re-noise criterion's
  o.criterion = SelectCriterion::Renoise;
  SelectOptions renoise = o;
  o.rhm_margin = 1.25;
  const Selection a = select_aso_options(in.V, in.F, e, rule, o);
  ASSERT_GT(a.patches, 0);
  // The ASO stage is untouched by the margin.
  const Selection plain = select_aso_options(in.V, in.F, e, rule, renoise);
  EXPECT_EQ(a.aso_chosen, plain.aso_chosen);
  for (size_t i = 0; i < 5; ++i) EXPECT_EQ(a.candidates[i].score, plain.candidates[i].score);
  // Contenders: rhm (noise-scaled), rhm-mid (1 / 1.25 at radius 2), rhm-strong (1), rhm-wide-mid,
  // rhm-wide (radius 3); then the probes.
  const auto rhm = [&a](size_t i) { return std::get<RhmOptions>(a.candidates.at(i).options); };
  ASSERT_GE(a.candidates.size(), 12u);
  EXPECT_DOUBLE_EQ(rhm(5).sigma_s, std::min(1.0, std::max(0.35, 1.75 * e.noise_level)));
  EXPECT_DOUBLE_EQ(rhm(6).sigma_s, 0.8);
  EXPECT_EQ(rhm(7).sigma_s, 1.0);
  EXPECT_DOUBLE_EQ(rhm(8).sigma_s, 0.8);
  EXPECT_EQ(rhm(8).radius, 3.0);
  EXPECT_EQ(rhm(9).sigma_s, 1.0);
  EXPECT_EQ(rhm(9).radius, 3.0);
  // The step below's neighbour is the contender at 1 (shared, not run twice); every contender has
  // its upper neighbour (sigma-s x 1.25, the same radius); probes have none and never win.
  EXPECT_EQ(a.candidates[6].neighbour, 7);
  EXPECT_EQ(a.candidates[8].neighbour, 9);
  for (size_t i = 5; i < a.candidates.size(); ++i) {
    const SelectCandidate& t = a.candidates[i];
    EXPECT_EQ(t.probe, i >= 10) << t.label;
    EXPECT_EQ(t.method_renoise.size(), 5u) << t.label;
    if (t.probe) {
      EXPECT_EQ(t.neighbour, -1);
      continue;
    }
    ASSERT_GE(t.neighbour, 5) << t.label;
    const size_t up = static_cast<size_t>(t.neighbour);
    EXPECT_NEAR(rhm(up).sigma_s, std::min(2.0, 1.25 * rhm(i).sigma_s), 1e-12);
    EXPECT_EQ(rhm(up).radius, rhm(i).radius);
    EXPECT_EQ(t.margin_score, std::max(t.method_score, a.candidates[up].method_score));
  }
  const SelectCandidate& won = a.candidates.at(static_cast<size_t>(a.chosen));
  EXPECT_FALSE(won.probe);
  for (size_t i = 5; i < a.candidates.size(); ++i)
    if (!a.candidates[i].probe) EXPECT_GE(a.candidates[i].margin_score, won.margin_score);
  // Deterministic; off (0) gives the plain three.
  EXPECT_EQ(select_aso_options(in.V, in.F, e, rule, o).chosen, a.chosen);
  EXPECT_EQ(plain.candidates.size(), 8u);
  SelectOptions bad = renoise;
  bad.rhm_margin = 0.9;
  EXPECT_THROW(select_aso_options(in.V, in.F, e, rule, bad), InvalidParameterError);
}

TEST(SelectMargin, TheWorseOfAContenderAndItsUpperNeighbourDecides) {
  // 0: ASO's winner; 1: RHM at sigma-s 1, best alone, but its neighbour 2 (a probe at 1.25)
  // collapses; 3: RHM at 0.8, whose neighbour is 1. 3 wins with the margin, 1 without it.
  const std::vector<double> score{1.0, 0.5, 3.0, 0.6};
  const std::vector<int> neighbour{-1, 2, -1, 1};
  const std::vector<char> probe{0, 0, 1, 0};
  EXPECT_EQ(detail::margin_scores(score, neighbour), (std::vector<double>{1.0, 3.0, 3.0, 0.6}));
  EXPECT_EQ(detail::pick_with_margin(score, neighbour, probe), 3u);
  EXPECT_EQ(detail::pick_with_margin(score, {-1, -1, -1, -1}, probe), 1u);
  // A probe never wins, however small its score; when every RHM point sits next to a cliff,
  // ASO's winner (no neighbour) keeps the method.
  EXPECT_EQ(detail::pick_with_margin({1.0, 0.9, 0.1}, {-1, 2, -1}, {0, 0, 1}), 1u);
  EXPECT_EQ(detail::pick_with_margin({1.0, 0.5, 3.0, 0.6}, {-1, 2, -1, 2}, {0, 0, 1, 0}), 0u);
  // Ties: the first (ASO's winner before RHM's candidates).
  EXPECT_EQ(detail::pick_with_margin({0.7, 0.7}, {-1, -1}, {0, 0}), 0u);
}

TEST(SelectOptions, TangentialNoiseIsJudgedInEveryDirection) {
  // Random-direction noise (the estimate reads a tangential share near 1): with the default
  // noise model SURE counts the error along every axis and the candidates carry the longer
  // vertex stage that auto then runs; with noise_model normal SURE judges it as noise along the
  // normals. Noise along the normals gives
  // the same selection either way, bit for bit.
  const TriMesh clean = cube(12);  // 1728 faces: the whole mesh is the one patch
  NoiseOptions n;
  n.level = 0.6;
  n.seed = 1;
  n.direction = NoiseDirection::Random;
  const TriMesh in{add_noise(clean.V, clean.F, n), clean.F};
  const MeshEstimate e = estimate(in.V, in.F);
  ASSERT_TRUE(reads_tangential_noise(e)) << e.tangential_share << " " << e.tail_ratio;
  ASSERT_GE(e.noise_level, 0.25);  // the method level runs
  SelectOptions normal;
  normal.noise_model = SelectNoiseModel::Normal;
  const AsoOptions rule = std::get<AsoOptions>(choose_options(e, "aso").options);
  const Selection t = select_aso_options(in.V, in.F, e, rule);
  const Selection u = select_aso_options(in.V, in.F, e, rule, normal);
  ASSERT_EQ(t.faces, in.F.rows());
  EXPECT_TRUE(t.every_axis);
  EXPECT_FALSE(u.every_axis);
  EXPECT_EQ(std::get<AsoOptions>(t.candidates[3].options).vertex.iterations, 100);  // cad
  EXPECT_EQ(std::get<AsoOptions>(u.candidates[3].options).vertex.iterations, 30);
  // SURE in every direction estimates the chosen result's true squared position error per vertex
  // (units of the per-axis noise variance; 3 for the input itself).
  const double sd = e.noise_level * e.mean_edge_length;
  MethodOptions trial = chosen(t).options;
  if (auto* a = std::get_if<AsoOptions>(&trial)) a->cg_tolerance = 0;
  const Vertices f = denoise(in, trial).V;
  const double truth = (f - clean.V).squaredNorm() / (static_cast<double>(f.rows()) * sd * sd);
  EXPECT_NEAR(chosen(t).sure, truth, 0.35) << truth;
  // On this CAD shape the model that matches the noise picks the better result.
  const auto msae = [&](const MethodOptions& o) {
    return normal_error(denoise(in, o).V, clean.V, clean.F).msae;
  };
  EXPECT_LT(msae(chosen(t).options), msae(chosen(u).options))
      << chosen(t).label << " " << chosen(u).label;
  const AutoChoice c = choose_options(in.V, in.F);  // auto says how it judged
  EXPECT_NE(c.reason.find("the error counted along every axis for tangential noise"), std::string::npos)
      << c.reason;
  // Along the normals the estimate does not read tangential: the same selection bit for bit.
  const TriMesh along = noisy(clean, 0.4, 1);
  const MeshEstimate ea = estimate(along.V, along.F);
  ASSERT_FALSE(reads_tangential_noise(ea)) << ea.tangential_share;
  const Selection a = select_aso_options(along.V, along.F, ea, rule);
  const Selection b = select_aso_options(along.V, along.F, ea, rule, normal);
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  EXPECT_FALSE(a.every_axis);
  EXPECT_EQ(a.chosen, b.chosen);
  for (size_t i = 0; i < a.candidates.size(); ++i) {
    EXPECT_EQ(a.candidates[i].score, b.candidates[i].score);
    EXPECT_EQ(a.candidates[i].method_score, b.candidates[i].method_score);
    EXPECT_EQ(a.candidates[i].sure, b.candidates[i].sure);
  }
}
