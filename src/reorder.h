// A cache-friendly order for a mesh's faces and vertices (private header). denoise() runs every
// method on the mesh in this order and returns its results in the caller's order: neighbours
// that are near on the surface are then near in memory, which at a million faces decides the
// speed of every pass over them (meshes from subdivision or scanners often interleave distant
// parts). Only the order of floating-point sums changes, so results agree to round-off.
#pragma once

#include <vector>

#include "meshdenoise/mesh.h"

namespace meshdenoise::detail {

struct MeshOrder {
  std::vector<int> face_order;    ///< new face i is old face face_order[i]
  std::vector<int> vertex_order;  ///< new vertex i is old vertex vertex_order[i]
  std::vector<int> vertex_rank;   ///< old vertex v is new vertex vertex_rank[v]
};

/// Faces along a Morton (Z-order) curve through their centroids in the bounding box, ties in
/// input order; vertices by first use in that face order, unreferenced ones last in input order.
MeshOrder locality_order(const Vertices& V, const Faces& F);

/// (V, F) renumbered by order.
Vertices reorder_vertices(const Vertices& V, const MeshOrder& order);
Faces reorder_faces(const Faces& F, const MeshOrder& order);
/// Rows of per-vertex or per-face values in the new order back to the old order.
Vertices vertices_to_input_order(const Vertices& V, const MeshOrder& order);
Vectors faces_to_input_order(const Vectors& N, const MeshOrder& order);

}  // namespace meshdenoise::detail
