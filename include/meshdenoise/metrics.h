// Error metrics of the field (paper section 5.3; docs/methods/metrics.md).
#pragma once

#include "meshdenoise/mesh.h"

namespace meshdenoise {

struct NormalError {
  double msae = 0;            ///< mean over faces of theta^2, theta in radians: unit rad^2
  double mean_angle_deg = 0;  ///< mean of theta in degrees
  int flipped = 0;            ///< faces with theta > 90 degrees
};

/// Per-face #F angles theta in [0, pi] radians between the face normals of result and reference
/// (same F), atan2(|n1 x n2|, n1 . n2). A face degenerate (zero area) in exactly one of the two
/// gets pi/2, in both 0. Throws MismatchError if V sizes differ, InvalidMeshError if F is invalid.
Eigen::VectorXd face_normal_angles(const VerticesRef& result, const VerticesRef& reference,
                                   const FacesRef& F);

/// MSAE and friends over face_normal_angles. Faces degenerate in either mesh count with theta = 0
/// only if both are degenerate, else pi/2. Throws MismatchError if V sizes differ.
NormalError normal_error(const VerticesRef& result, const VerticesRef& reference,
                         const FacesRef& F);

struct VertexError {
  double ev2 = 0;       ///< E_v,2 in the mesh's length unit
  double ev2_bbox = 0;  ///< E_v,2 divided by the reference's bounding-box diagonal
};

/// E_v,2 of Zheng et al. 2011: sqrt(1/(3 sum A) sum_i sum_{j in F(i)} A_j dist(v_i, G)^2), A the
/// face areas of the result, dist the exact point-to-triangle distance to the reference surface G
/// (CGAL AABB tree; degenerate reference triangles count as their edges). The reference may have
/// any connectivity; unreferenced result vertices weigh nothing. Queries run on two threads; the
/// result does not depend on that. Throws InvalidMeshError if either mesh is invalid, the result
/// has zero total area or the reference a zero bounding-box diagonal.
VertexError vertex_error(const TriMeshRef& result, const TriMeshRef& reference);

}  // namespace meshdenoise
