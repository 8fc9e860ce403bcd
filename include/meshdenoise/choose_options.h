// The auto preset: a method's parameters chosen from the mesh itself (estimate(): noise level
// and feature score) by rules fitted on a training corpus of seeded noise on clean meshes; for
// ASO the rule's choice is then checked against the presets by trying them on patches, and the
// winner against RHM, or below the method level's noise floor the global bilateral filter
// scored beside them (select_aso_options: `options` may then be RhmOptions or
// BnfGlobalOptions).
// docs/methods/auto.md gives the rules, the corpus and how well they do on meshes they never saw.
#pragma once

#include <string>
#include <string_view>

#include "meshdenoise/estimate.h"
#include "meshdenoise/mesh.h"
#include "meshdenoise/methods.h"
#include "meshdenoise/progress.h"
#include "meshdenoise/select_options.h"

namespace meshdenoise {

struct AutoChoice {
  MethodOptions options;  ///< the method's defaults with the estimated fields replaced
  MeshEstimate estimate;  ///< what the choice was made from
  std::string reason;     ///< one line: the estimates, the rule's values, what was tried and chosen
  Selection selection;    ///< ASO's trial of candidates (patches 0: none was run)
};

/// Parameters of `method` ("aso", "l0", ...; every method has an auto choice) for (V, F):
/// estimate(V, F), then the method's rule; for ASO then select_aso_options(V, F, estimate,
/// rule's choice, select), whose winner is the result: ASO's options, or RHM's where the method
/// level (select.methods aso-and-rhm, the default; noise level >= select.method_min_noise)
/// switched, or bnf-global's below that level where it scored best or the smooth regime won
/// (select.smooth_method), which `reason` then says. Deterministic; the cost is that of
/// estimate() (linear in the mesh size) plus, for ASO, the selection's (bounded: per patch of
/// select.patch_faces faces, on select.patches patches; select_aso_options lists the runs).
/// For "rhm": sigma-s = 1.75 x the noise level within [0.35, 1] at radius 2 (the method level's
/// `rhm` setting), and from select.method_min_noise up the RHM setting the method level ranks
/// first (select_aso_options with select.methods aso-and-rhm whatever it is given, the re-noise
/// criterion; Selection::rhm_chosen): the same RHM that auto runs where it switches to RHM.
/// For "bnf-local" and "tv": the setting of a grid (bnf-local: 5 sigma-s x 4 iterations; tv:
/// alpha 1-16) that select_method_settings ranks first (the rule's values, or TV's defaults,
/// where nothing is tried).
/// Where the estimate reads tangential (random-direction) noise from level 0.1 up (tangential_share
/// above 0.5 with tail_ratio below 2), a Zhang et al. vertex stage (ASO's, auto's bnf-global's)
/// runs 100 iterations instead of 30, and `reason` ends by saying so.
/// Methods without a fitted rule keep their defaults, and `reason` says so; so does a mesh
/// estimate() cannot measure (too small to fit: `estimate.samples` is 0), which is not tried
/// either.
/// `progress`, where given, is called with stage "auto" after the estimate and between the
/// trial's phases (select_aso_options), so that a caller may cancel by throwing from it.
/// Throws InvalidParameterError for an unknown method or bad select options, InvalidMeshError
/// for an invalid mesh.
AutoChoice choose_options(const VerticesRef& V, const FacesRef& F,
                          std::string_view method = "aso", const SelectOptions& select = {},
                          const ProgressCallback& progress = {});

/// The rule alone, for an estimate already at hand (choose_options is estimate(), this, then
/// for ASO the selection); an estimate with samples 0 stands for none and gives the method's
/// defaults.
AutoChoice choose_options(const MeshEstimate& estimate, std::string_view method = "aso");

}  // namespace meshdenoise
