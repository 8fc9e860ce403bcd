// The auto preset: a method's parameters chosen from the mesh itself (estimate(): noise level
// and feature score) by rules fitted on a training corpus of seeded noise on clean meshes.
// docs/methods/auto.md gives the rules, the corpus and how well they do on meshes they never saw.
#pragma once

#include <string>
#include <string_view>

#include "meshdenoise/estimate.h"
#include "meshdenoise/mesh.h"
#include "meshdenoise/methods.h"

namespace meshdenoise {

struct AutoChoice {
  MethodOptions options;  ///< the method's defaults with the estimated fields replaced
  MeshEstimate estimate;  ///< what the choice was made from
  std::string reason;     ///< one line: the estimates and the rule that turned them into values
};

/// Parameters of `method` ("aso", "l0", ...; every method has an auto choice) for (V, F):
/// estimate(V, F), then the method's rule. Deterministic; the cost is that of estimate() (linear
/// in the mesh size). Methods without a fitted rule keep their defaults, and `reason` says so;
/// so does a mesh estimate() cannot measure (too small to fit: `estimate.samples` is 0).
/// Throws InvalidParameterError for an unknown method, InvalidMeshError for an invalid mesh.
AutoChoice choose_options(const VerticesRef& V, const FacesRef& F,
                          std::string_view method = "aso");

/// The rule alone, for an estimate already at hand (choose_options is estimate() then this);
/// an estimate with samples 0 stands for none and gives the method's defaults.
AutoChoice choose_options(const MeshEstimate& estimate, std::string_view method = "aso");

}  // namespace meshdenoise
