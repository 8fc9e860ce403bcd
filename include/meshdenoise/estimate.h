// Measuring a mesh before denoising it: the level of its noise and how feature-rich it is.
// docs/methods/estimate.md describes the method and its measured accuracy.
#pragma once

#include <string_view>
#include <variant>

#include "meshdenoise/mesh.h"
#include "meshdenoise/topology.h"

namespace meshdenoise {

/// Patches of a sampled estimate (EstimateOptions::max_faces).
inline constexpr int kEstimatePatches = 50;

struct EstimateOptions {
  /// Passes of the light bilateral smoothing of the face normals that separates the sides of
  /// sharp features for the local fits. The feature score smooths 6 passes more, at a width
  /// that grows with the estimated noise. Default 4. Range [0, 100].
  int smoothing_iterations = 4;
  /// Width of the smoothing's Gaussian on normal differences |n_i - n_j| (unit normals, so in
  /// [0, 2]). Default 0.4. Range (0, 10].
  double smoothing_sigma = 0.4;
  /// Smoothed normals more than this many degrees apart lie on different sides of a sharp feature;
  /// an edge whose two faces are further apart counts as sharp. Default 30. Range [5, 85].
  double feature_angle_deg = 30.0;
  /// Meshes with more faces are measured on kEstimatePatches connected patches of
  /// max_faces / kEstimatePatches faces each, grown from evenly spaced faces: the estimates are
  /// statistics over the whole surface, and the whole of a 1.1M-face mesh took 4.5 s. 0: always
  /// the whole mesh. Default 250000. Range 0 or [10000, 1e9].
  int max_faces = 250000;

  /// Throws InvalidParameterError naming the field and its range.
  void validate() const;
};

struct MeshEstimate {
  /// Standard deviation of the noise along the surface normal, in units of the mean edge length
  /// of the underlying clean mesh: the `level` of add_noise / `meshdenoise noise --level` for
  /// normal-direction noise. Random-direction noise of level k reads k / sqrt(3), the standard
  /// deviation of its normal component (about 10 % less at k = 0.8). 0 for a clean, smooth or
  /// piecewise flat mesh; fine detail is told from noise by detail_ratio.
  double noise_level = 0;
  /// The same standard deviation in the mesh's length unit.
  double noise_std = 0;
  /// Estimated mean edge length of the clean mesh (mesh units), the unit of noise_level: the
  /// edges projected onto smoothed tangent planes, which removes the lengthening by normal noise,
  /// corrected for the lengthening by tangential noise when the residuals look like
  /// random-direction noise.
  double mean_edge_length = 0;
  /// mean_edge_length(V, F) of the input as given (mesh units).
  double input_mean_edge_length = 0;
  /// How feature-rich the shape is: the share in [0, 1] of the interior edges whose two faces'
  /// normals stay more than feature_angle_deg apart after a feature-preserving smoothing that
  /// widens with the noise. Clean CAD parts read 0.01-0.1, smooth organic shapes 0-0.015, but
  /// organic detail at the mesh's resolution reads like CAD and noise above 0.5 adds 0.1-0.2
  /// everywhere (docs/methods/estimate.md), so there is no cad/smooth class.
  double feature_score = 0;
  /// Share of the samples beyond 5 x noise_std of their fit (dropped from noise_level as
  /// outliers): about 6e-7 for Gaussian noise, more for impulsive noise (a fraction of the
  /// vertices moved), features misfit and fits that fail.
  double outlier_share = 0;
  /// The root mean square of every sample's offset, outliers kept, in the unit of noise_level:
  /// for impulsive noise of level k on a fraction p of the vertices about k sqrt(p), where
  /// noise_level reads the smaller deviation of the bulk.
  double rms_level = 0;
  /// r = s3^2 / s2^2, the variance of a vertex's offset from a quadric fitted to its 3-ring over
  /// that of one fitted to its 2-ring (robust, on up to 3000 sampled vertices, each ring on the
  /// vertex's side of a sharp feature; 1 with fewer than 100 of them): 0.97-1.05 for normal
  /// noise, 0.7-0.97 for random-direction noise without detail, 2.1-5.8 on the clean shared
  /// organic meshes, whose detail is finer than the fit. noise_level and rms_level count only
  /// the part that does not grow with the neighbourhood: the 2-ring residual's deviation times
  /// sqrt(clamp((g - r) / (g - 1.1), 0, 1)), g = 1.5^3 (docs/methods/estimate.md, step 6).
  double detail_ratio = 1;
  /// The share in [0, 1] of the 2-ring residual's variance that detail_ratio attributes to detail
  /// rather than noise, 1 - (noise_level / the 2-ring residual's level)^2: 0 for noise alone,
  /// 1 where all of it grows like detail (noise_level 0).
  double detail_share = 0;
  /// How much of the noise is tangential, in [0, 1]: the excess kurtosis of the fits' residuals
  /// against that of random-direction noise (whose normal component, a Gaussian times a uniform,
  /// is heavier-tailed than Gaussian noise along the normals), less a margin for features and
  /// detail: 0 for noise along the normals, about 1 for random-direction noise, whose
  /// tangential deviation per axis equals noise_std.
  double tangential_share = 0;
  /// The same ratio before the clamp to [0, 1]: near 1 (0.8-1.3) for random-direction noise, 3-8
  /// for impulsive noise (a fraction of the vertices moved: heavier tails than tangential noise
  /// gives), so tangential_share 1 with a tail_ratio far above 1 is impulsive, not tangential.
  double tail_ratio = 0;
  /// Vertices whose local fit entered the noise estimate (the others have fewer than five
  /// neighbours within two rings, or a degenerate neighbourhood, or no faces).
  int samples = 0;
  /// Faces the estimate was made on: all of the mesh's, or those of the patches when it has more
  /// than EstimateOptions::max_faces.
  int faces_measured = 0;
};

/// A MeshEstimate field as the tools report it, under this key: `meshdenoise info --json` and
/// md.info at their top level, `denoise --json` in its "estimate" object.
struct EstimateField {
  std::string_view key;
  std::variant<double MeshEstimate::*, int MeshEstimate::*> member;
};

/// Every reported field, in the order printed (input_mean_edge_length is info's own
/// mean_edge_length, so it is not repeated). The one list of them.
inline constexpr EstimateField kEstimateFields[] = {
    {"noise_level", &MeshEstimate::noise_level},
    {"noise_std", &MeshEstimate::noise_std},
    {"feature_score", &MeshEstimate::feature_score},
    {"outlier_share", &MeshEstimate::outlier_share},
    {"rms_level", &MeshEstimate::rms_level},
    {"detail_ratio", &MeshEstimate::detail_ratio},
    {"detail_share", &MeshEstimate::detail_share},
    {"tangential_share", &MeshEstimate::tangential_share},
    {"tail_ratio", &MeshEstimate::tail_ratio},
    {"clean_mean_edge_length", &MeshEstimate::mean_edge_length},
    {"estimate_samples", &MeshEstimate::samples},
    {"estimate_faces", &MeshEstimate::faces_measured},
};

/// Estimates noise level and feature score of (V, F) in time linear in its size. Works on open,
/// multi-component, non-manifold and inconsistently oriented meshes; invariant under uniform
/// scaling and rigid motion. Throws InvalidParameterError for bad options, InvalidMeshError for
/// an invalid mesh (validate_mesh), a zero mean edge length, or when no vertex has a
/// neighbourhood to fit (fewer than five usable neighbours everywhere: a mesh too small to tell).
MeshEstimate estimate(const VerticesRef& V, const FacesRef& F, const EstimateOptions& options = {});
/// The same with (V, F)'s topology at hand (build_topology(F, #V)), which it would otherwise
/// build: auto's choice builds it once for the estimate and the trial's patches. Also throws
/// InvalidParameterError when topo was built for another mesh size.
MeshEstimate estimate(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                      const EstimateOptions& options = {});

/// Whether `e` reads random-direction (tangential) noise: tangential_share above 0.5 with
/// tail_ratio below 2 (impulsive noise reads a share of 1 too, from heavier tails: 3.6-7.7 at
/// 10-30 % of the vertices against 0.8-1.3) and noise_level from 0.1 (random directions at 0.1
/// read 0.056-0.07, where the share is least reliable). Auto's vertex stage and its trial's noise
/// model follow it (docs/methods/auto.md, "Tangential noise").
bool reads_tangential_noise(const MeshEstimate& e);

}  // namespace meshdenoise
