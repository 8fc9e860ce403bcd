// The auto preset's second stage for ASO: choose among a few parameter sets by trying them on
// patches of the input, scored without ground truth (docs/methods/auto.md). The rule of
// choose_options() settles between the CAD regime (sigma 0.5-0.8) and the organic one (sigma
// 1.3-3) because the estimates cannot tell the two apart; trying both can.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "meshdenoise/aso.h"
#include "meshdenoise/enum_names.h"
#include "meshdenoise/estimate.h"
#include "meshdenoise/mesh.h"
#include "meshdenoise/progress.h"
#include "meshdenoise/methods.h"
#include "meshdenoise/parameters.h"

namespace meshdenoise {

/// Whose result stands for the clean patch in the re-noise score.
enum class SelectStandIn {
  Rule,           ///< the rule's result
  RuleAndSmooth,  ///< the rule's and preset smooth's, the scores combined
  Every,          ///< every ASO candidate's, the scores combined
};

template <>
struct EnumNames<SelectStandIn> {
  static constexpr std::array<std::string_view, 3> names{"rule", "rule-and-smooth", "every"};
};

/// Which methods' candidates the trial runs.
enum class SelectMethods {
  Aso,        ///< ASO's five parameter sets: auto stays with ASO
  /// those, then ASO's winner against RHM at three settings (method-level choice), or below
  /// its noise floor bnf-global scored beside them (select-smooth-method)
  AsoAndRhm,
};

template <>
struct EnumNames<SelectMethods> {
  static constexpr std::array<std::string_view, 2> names{"aso", "aso-and-rhm"};
};

/// Whether auto tries the global bilateral normal filter besides ASO (and RHM).
enum class SelectSmooth {
  Aso,        ///< no: ASO's winner stays (or the method level's)
  BnfGlobal,  ///< at kSmoothBnfGlobal's setting: below select-method-min-noise scored in stage 1
              ///< (it runs where it scores best, or where ASO's winner is in the smooth regime,
              ///< rule-smooth or smooth, and SURE rates it better; under the re-noise criterion
              ///< there always); from it on, under the SURE criterion, one of SURE's contenders
};

template <>
struct EnumNames<SelectSmooth> {
  static constexpr std::array<std::string_view, 2> names{"aso", "bnf-global"};
};

/// How the method level (stage 2) judges its contenders.
enum class SelectCriterion {
  /// Re-noised MSAE against ASO's five results, x exp(w x correlation).
  Renoise,
  /// Stein's unbiased estimate of the vertex positions' mean squared error (Monte-Carlo SURE),
  /// which needs no stand-in; ASO with the quadratic norm joins the contenders.
  Sure,
};

template <>
struct EnumNames<SelectCriterion> {
  static constexpr std::array<std::string_view, 2> names{"renoise", "sure"};
};

/// The noise SURE assumes, and the vertex stage the candidates run with.
enum class SelectNoiseModel {
  Normal,    ///< along the normals, at the estimated level
  Estimate,  ///< as the estimate reads it: where it reads tangential noise
             ///< (reads_tangential_noise) in every direction at the estimated level per axis,
             ///< with the longer vertex stage auto then runs; else along the normals
};

template <>
struct EnumNames<SelectNoiseModel> {
  static constexpr std::array<std::string_view, 2> names{"normal", "estimate"};
};

struct SelectOptions {
  SelectStandIn stand_in = SelectStandIn::Rule;
  SelectCriterion criterion = SelectCriterion::Sure;
  SelectMethods methods = SelectMethods::AsoAndRhm;
  double method_min_noise = 0.25;
  SelectSmooth smooth_method = SelectSmooth::BnfGlobal;
  double rhm_margin = 0;
  double bnf_sure_weight = 0.85;
  double thin_share = 0.2;
  int patches = 3;
  int patch_faces = 2000;
  int seed = 1;
  double correlation_weight = 0.5;
  SelectNoiseModel noise_model = SelectNoiseModel::Estimate;

  static const std::vector<Parameter<SelectOptions>>& parameters();
  /// Throws InvalidParameterError naming the parameter and its range.
  void validate() const;
  /// Whether, below the method level, the trial adds ASO's first-order candidate on a mesh whose
  /// share of thin faces (count_thin_faces / #F) is `share`.
  bool tries_first_order(double share) const { return thin_share < 1 && share >= thin_share; }
};

inline const std::vector<Parameter<SelectOptions>>& SelectOptions::parameters() {
  using O = SelectOptions;
  static const std::vector<Parameter<O>> table{
      parameter(&O::stand_in, {.name = "select-stand-in",
                               .doc = "whose result stands for the clean patch among ASO's "
                                      "candidates: rule, rule-and-smooth or every candidate's "
                                      "(scores combined by the geometric mean of each one's "
                                      "ratio to its best)"}),
      parameter(&O::methods, {.name = "select-methods",
                              .doc = "candidates tried: aso (ASO's five parameter sets) or "
                                     "aso-and-rhm (then ASO's winner against RHM at three "
                                     "settings, or below select-method-min-noise bnf-global "
                                     "scored beside ASO's five: auto may switch method)"}),
      parameter(&O::criterion,
                {.name = "select-criterion",
                 .doc = "score of the method level: renoise (re-noised MSAE against ASO's "
                        "results) or sure (Monte-Carlo SURE of the vertex positions, no stand-in, "
                        "between ASO's winner, ASO with the quadratic norm at alpha 1 and 0.5, "
                        "the RHM setting the re-noise score ranks first and, with "
                        "select-smooth-method bnf-global, bnf-global; no RHM margin)"}),
      parameter(&O::method_min_noise,
                {.name = "select-method-min-noise",
                 .doc = "estimated noise level below which the method level is not tried (ASO "
                        "or bnf-global, select-smooth-method): at 0.2 on held-out CAD meshes it "
                        "picked RHM at sigma-s 1 for 1.1-1.5x ASO's MSAE, above 0.3 it gained up "
                        "to 3x",
                 .unit = "mean edge lengths",
                 .range = closed(0, 10)}),
      parameter(&O::smooth_method,
                {.name = "select-smooth-method",
                 .doc = "aso: ASO's candidates (and the method level's) only; bnf-global also "
                        "tries the global bilateral normal filter (its lambda set from the "
                        "estimated level; kSmoothBnfGlobal in src/select_options.cpp): below "
                        "select-method-min-noise scored beside ASO's five and run where it scores "
                        "best or, where ASO's winner is in the smooth regime (rule-smooth or "
                        "smooth: preset smooth's sigma), where SURE rates it better than that "
                        "winner (select-criterion sure; under renoise there always), from it on "
                        "one of SURE's contenders (select-criterion sure); measured in "
                        "docs/methods/auto.md",
                 .applies_when = "select-methods aso-and-rhm"}),
      parameter(&O::rhm_margin,
                {.name = "select-rhm-margin",
                 .doc = "0: off; else a step m > 1: the method level also tries RHM at sigma-s "
                        "1 / m (radius 2 and 3) and judges each RHM contender by the worse of "
                        "its score and that of sigma-s x m, a margin from RHM's collapse above "
                        "the best sigma-s (on the held-out set m = 1.25 cut the worst neighbour "
                        "but cost 1.05x on balance: off by default); only with select-criterion "
                        "renoise",
                 .range = closed(0, 2)}),
      parameter(&O::bnf_sure_weight,
                {.name = "select-bnf-sure-weight",
                 .doc = "factor on bnf-global's SURE where the method level compares it with the "
                        "other contenders (select-criterion sure, from select-method-min-noise "
                        "up): SURE of the positions reads its normal field's results worse than "
                        "their normals are (docs/methods/auto.md, \"bnf-global above the floor\"); "
                        "a negative SURE is divided by it instead; 1: SURE as it is",
                 .range = open_closed(0, 100),
                 .applies_when = "select-criterion sure"}),
      parameter(&O::thin_share,
                {.name = "select-thin-share",
                 .doc = "share of thin faces (quality 4 sqrt(3) area / sum of squared edge "
                        "lengths below 0.3) from which, below select-method-min-noise, ASO with "
                        "the first-order operator (preset smooth, operator gradient) joins the "
                        "trial and SURE decides between ASO's winner, bnf-global and it (ASO's "
                        "second-order operator fails on such faces: docs/methods/aso.md, Known "
                        "behaviour); 1: never",
                 .range = closed(0, 1),
                 .applies_when = "select-methods aso-and-rhm"}),
      parameter(&O::patches, {.name = "select-patches",
                              .doc = "connected patches of the input the candidates run on; 0 "
                                     "turns the selection off (the rule alone)",
                              .range = closed(0, 64)}),
      parameter(&O::patch_faces, {.name = "select-patch-faces",
                                  .doc = "faces per patch (the whole mesh when it has fewer "
                                         "than the patches together)",
                                  .range = closed(50, 1000000)}),
      parameter(&O::seed, {.name = "select-seed",
                           .doc = "seed of the re-noising (patch k uses seed + k)",
                           .range = closed(0, 1000000000)}),
      parameter(&O::correlation_weight,
                {.name = "select-correlation-weight",
                 .doc = "w of the score MSAE x exp(w x correlation): how much structure in the "
                        "removed displacement counts against a candidate",
                 .range = closed(0, 100)}),
      parameter(&O::noise_model,
                {.name = "select-noise-model",
                 .doc = "noise SURE assumes: normal (along the normals at the estimated level) or "
                        "estimate (where the estimate reads tangential noise: every direction at "
                        "the estimated level per axis, and the candidates run the longer vertex "
                        "stage auto gives such inputs; else along the normals). The re-noising "
                        "stays along the normals either way"}),
  };
  return table;
}

struct SelectCandidate {
  /// rule, rule-sharp, rule-smooth, cad, smooth; with the SURE criterion quadratic,
  /// quadratic-strong; rhm, rhm-strong, rhm-wide; with a margin also rhm-mid, rhm-wide-mid and
  /// probes (a contender's label + "-up"); with SelectSmooth::BnfGlobal bnf-global, below the
  /// method level's noise floor scored with ASO's five in stage 1, from it on (SURE) after RHM's;
  /// below the floor on a mesh of thin faces (SelectOptions::thin_share) first-order after it
  std::string label;
  /// What it runs: ASO's for the first five and the quadratic ones, then RHM's (or bnf-global's;
  /// first-order: ASO's preset smooth with RegularizerOperator::Gradient)
  MethodOptions options;
  /// The re-noise MSAEs as ratios to the best candidate's (geometric mean over the stand-ins)
  /// x exp(w x correlation); the smallest wins.
  double score = 0;
  double renoise_msae = 0;  ///< MSAE (rad^2) against the first stand-in (the rule's result), mean over patches
  std::vector<double> renoise;  ///< the same against each stand-in (Selection::stand_ins); ASO's five and bnf-global
  double correlation = 0;   ///< neighbour correlation of the removed displacement, mean
  /// Stage 2 (SelectMethods::AsoAndRhm), for ASO's winner (re-noise criterion only) and RHM's
  /// candidates (0 and empty for the rest): the re-noise MSAEs against each of the five ASO
  /// candidates' results, and the score from them as `score` is from `renoise`; the smallest
  /// wins (with the SURE criterion: the smallest among RHM's is SURE's RHM contender).
  std::vector<double> method_renoise;
  double method_score = 0;
  /// Stage 2, RHM's candidates: the index of the one at 1.25 x this one's sigma-s and the same
  /// radius (-1: none), and max(method_score, its method_score), what stage 2 compares (ASO's
  /// winner: its method_score); a probe is only such a neighbour, scored but never chosen.
  int neighbour = -1;
  double margin_score = 0;
  bool probe = false;
  /// SURE's contenders only (sure_contender; 0 for the rest): in stage 2 with
  /// SelectCriterion::Sure ASO's winner, the quadratic norm's, the RHM setting the re-noise score
  /// ranks first and, with SelectSmooth::BnfGlobal, bnf-global; below the method level's floor
  /// ASO's winner and bnf-global where the smooth regime's switch was put to SURE, with
  /// first-order where it was tried. The mean over the patches of Stein's unbiased estimate of
  /// the squared position error per vertex, in units of the noise variance (1: no better than
  /// the input; can be below 0 by the estimate's scatter); the smallest wins.
  double sure = 0;
  bool sure_contender = false;
};

struct Selection {
  std::vector<SelectCandidate> candidates;
  int chosen = 0;      ///< index into candidates (0, the rule, when nothing was tried)
  /// The winner of stage 1 among ASO's five (chosen unless stage 2 or bnf-global took another)
  int aso_chosen = 0;
  /// Candidates [0, first_stage) are stage 1's (ASO's five, then bnf-global below the method
  /// level's noise floor), the rest stage 2's
  int first_stage = 0;
  /// Stage 2's first RHM setting by its re-noise score (with a margin: its margin score), the
  /// one it puts against ASO's winner (or, under SURE, SURE's RHM contender); -1 without stage 2
  int rhm_chosen = -1;
  std::vector<int> stand_ins;  ///< candidates whose results stood for the clean patch
  /// The estimate read tangential noise under noise_model Estimate: SURE counted the error along
  /// every axis and the candidates ran the longer vertex stage
  bool every_axis = false;
  /// Share of (V, F)'s faces that are thin (count_thin_faces, mesh.h), measured below the method
  /// level: from options.thin_share on, first-order is tried there
  double thin_share = 0;
  int patches = 0;     ///< patches tried (0: none, the rule is kept)
  int faces = 0;       ///< faces over all patches
  double seconds = 0;  ///< wall time of the selection
};

/// Tries five parameter sets on `options.patches` connected patches of (V, F) (#V x 3, #F x 3;
/// grown breadth-first over shared vertices from evenly spaced face indices): the rule's choice
/// `rule`, the rule's alpha with the sigma of preset cad and of preset smooth, and the presets
/// cad and smooth. Score (self-supervised re-noising): the rule's result on a patch stands for
/// the clean patch (options.stand_in: or several candidates' results, each one's MSAEs taken as
/// ratios to its best and combined by the geometric mean); seeded normal-direction noise at
/// e.noise_level is added to it; each candidate denoises that, and its MSAE against the
/// stand-in is multiplied by exp(w x correlation), the correlation across edges of the normal
/// displacement the candidate removes from the real patch (white for noise, positive where it
/// removes or adds structure: lost features, staircasing). `e` is estimate(V, F).
/// With options.methods AsoAndRhm (the default) and e.noise_level at least
/// options.method_min_noise a second stage follows: the winner among ASO's
/// five against RHM at three settings (sigma-s from e.noise_level, or 1 at radius 2 and 3),
/// each scored the same way against all five ASO candidates' results; `chosen` may then be an
/// RHM candidate. With options.rhm_margin m > 0, RHM also runs at sigma-s 1 / m (radius 2 and
/// 3), and each RHM contender is judged by the worse of its score and that of its upper
/// neighbour (sigma-s x m, run as a probe when it is not a contender): a margin from RHM's
/// collapse above the best sigma-s. With options.criterion Sure, RHM's three settings are ranked
/// by the re-noise score as above, and then ASO's winner, ASO with the quadratic norm (preset
/// smooth, sigma 1, alpha 1 and 0.5) and RHM's first are judged by Monte-Carlo SURE on the
/// patches: y the patch, f(y) the contender's result,
/// b = +-1 per vertex along the vertex normals of preset smooth's result (the clean normals'
/// stand-in; the noise lies along the normals), and with s = e.noise_level x e.mean_edge_length,
/// SURE = |y - f(y)|^2 - #V s^2 + 2 s^2 b . (f(y + eps b) - f(y)) / eps, eps = 0.3 s.
/// With options.smooth_method BnfGlobal, SURE also judges a bnf-global candidate (lambda from
/// e.noise_level and e.detail_share, down to bnf-global's default).
/// Below options.method_min_noise (no method level), with AsoAndRhm and options.smooth_method
/// BnfGlobal, a bnf-global candidate (lambda from e.noise_level) is scored with ASO's five in
/// stage 1 (one more run and its re-noised runs per patch) and chosen where it scores best or
/// where ASO's winner is rule-smooth or smooth and, with the SURE criterion, SURE (as above)
/// rates it below that winner (one perturbed run of each of the two per patch).
/// With options.noise_model Estimate (the default) and an estimate that reads tangential noise
/// (reads_tangential_noise: random directions), SURE's b is +-1 per coordinate and counts the
/// error along all three axes (3 per vertex for the input itself), and every candidate runs the
/// longer vertex stage auto gives such inputs (100 Zhang et al. iterations); the re-noising stays
/// along the normals (in random directions it took the smooth regime on CAD parts below the
/// method level: docs/methods/auto.md, "Tangential noise in the trial").
/// Deterministic (fixed seeds, patches from face indices). Cost, per patch of patch_faces
/// faces, whatever the mesh size: 5 + 5 x (stand-ins) ASO runs (10 with the default stand-in),
/// and with AsoAndRhm 3 RHM runs and 19 more re-noised runs (4 x 5, one shared with stage 1),
/// or below the floor 1 bnf-global run and its re-noised runs (1 x stand-ins);
/// with a margin, 5 RHM contenders and 2-3 probes, 6 runs each; with Sure, 2 quadratic and 3 RHM
/// runs (and 1 bnf-global run with BnfGlobal), the re-noise runs of RHM's settings (ASO's winner
/// is not re-noised there), and one perturbed run of each of the 4 (5) SURE contenders.
/// Nothing is tried (patches 0 in the result; the candidates listed, unscored) for
/// options.patches 0, an estimate with samples 0 or noise_level 0, or a mesh whose patches stop
/// short (components under patch_faces / 2 faces).
/// Throws InvalidParameterError for bad options, InvalidMeshError for an invalid mesh.
Selection select_aso_options(const VerticesRef& V, const FacesRef& F, const MeshEstimate& e,
                             const AsoOptions& rule, const SelectOptions& options = {});
/// The same with (V, F)'s topology at hand (build_topology(F, #V)), from which the patches are
/// cut; the overloads without it build it where the patches need it.
/// `progress`, where given, is called with stage "auto" between the trial's phases (outside any
/// parallel region; iteration = phases done of max_iterations), so that a caller may cancel by
/// throwing from it (progress.h).
Selection select_aso_options(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                             const MeshEstimate& e, const AsoOptions& rule,
                             const SelectOptions& options = {},
                             const ProgressCallback& progress = {});

/// The trial for another method's own settings (`--method bnf-local` and the like under auto):
/// ASO's five candidates run on the patches as in select_aso_options (stage 1 as there, with
/// options.methods treated as aso: no RHM, no bnf-global, no SURE), and their five results are
/// the stand-ins; each of `settings` (label and options; any one method) then runs on the
/// patches and on each stand-in re-noised, and gets the method level's re-noise score
/// (method_renoise, method_score: the re-noised MSAEs against the five as ratios to the best
/// setting's, geometric mean, x exp(w x correlation)). `chosen` is the first setting with the
/// smallest score (an index from first_stage on); aso_chosen stays ASO's winner. Nothing is
/// tried as in select_aso_options (patches 0; chosen then 0, the rule). Cost per patch: ASO's
/// 5 + 5 runs and 6 runs of each setting. Throws InvalidParameterError for bad options or an
/// empty `settings`, InvalidMeshError for an invalid mesh.
Selection select_method_settings(const VerticesRef& V, const FacesRef& F, const MeshEstimate& e,
                                 const AsoOptions& rule,
                                 const std::vector<SelectCandidate>& settings,
                                 const SelectOptions& options = {});
Selection select_method_settings(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                                 const MeshEstimate& e, const AsoOptions& rule,
                                 const std::vector<SelectCandidate>& settings,
                                 const SelectOptions& options = {},
                                 const ProgressCallback& progress = {});

}  // namespace meshdenoise
