// Parts of a mesh far apart in scale, denoised one by one. The noise estimate and every
// length-based parameter are per mesh, in units of its mean edge length, so a file holding a
// part 100x smaller than another is denoised at the wrong scale for one of them (measured: the
// larger of two such spheres came out 18x worse than alone). Preset auto therefore splits such a
// mesh into parts of one scale each and chooses for each part (docs/methods/auto.md, "Parts").
#pragma once

#include <vector>

#include "meshdenoise/denoise.h"
#include "meshdenoise/mesh.h"
#include "meshdenoise/methods.h"
#include "meshdenoise/progress.h"
#include "meshdenoise/topology.h"

namespace meshdenoise {

/// From this ratio of the largest to the smallest mean edge length among the components of at
/// least kScaleSpreadMinFaces faces, a mesh has parts of more than one scale: `meshdenoise info`
/// says so, and preset auto denoises them apart.
inline constexpr double kScalePartSpread = 4;

/// Some of a mesh's faces and the vertices they use, both as input ids in ascending order.
struct MeshPart {
  std::vector<int> faces;     ///< #Fp
  std::vector<int> vertices;  ///< #Vp
};

/// The parts of one scale each of (V, F): components sharing a vertex stay together; those of
/// kScaleSpreadMinFaces faces or more are grouped from the finest up, a group taking components
/// up to kScalePartSpread times its finest mean edge length; smaller components join the group
/// nearest in mean edge length (log scale). Largest part (by faces) first. Returns one part
/// holding every face and every referenced vertex where component_scale_spread(V, topo,
/// kScaleSpreadMinFaces) <= kScalePartSpread (without building the topology where at most one
/// vertex-connected set of faces is that large). Unreferenced vertices are in no part. Linear in
/// the mesh size. Throws InvalidMeshError for an invalid mesh.
std::vector<MeshPart> scale_parts(const TriMeshRef& mesh);

/// The part as a mesh of its own: V rows part.vertices, F of part.faces renumbered. Vertex and
/// face order follow the input's, so a part that was a mesh of its own comes back as it was.
/// InvalidParameterError for ids outside the mesh or a face using a vertex outside the part.
TriMesh part_mesh(const TriMeshRef& mesh, const MeshPart& part);

/// The faces without a far vertex (far_vertex_flags(), `far` #V) and the vertices they use:
/// what denoise(), choose_options() and inspect_mesh()'s estimate work on where a mesh has far
/// vertices. Every face and referenced vertex where none is far.
MeshPart near_part(const TriMeshRef& mesh, const std::vector<char>& far);

/// A mesh's spikes and what is left without them: far_vertex_flags() counted, and where some
/// vertex is far and near_part() keeps faces, that part and its part_mesh(). The one place
/// denoise(), choose_options(), inspect_mesh() and alpha_bbox_equivalent() decide what to hold out.
struct FarHoldOut {
  int far_vertices = 0;
  MeshPart near;  ///< empty unless held_out()
  TriMesh mesh;   ///< part_mesh(mesh, near); empty unless held_out()
  bool held_out() const { return mesh.F.rows() > 0; }
};
FarHoldOut hold_out_far_faces(const TriMeshRef& mesh);

/// What denoise_parts() did on one part.
struct PartResult {
  int faces = 0, vertices = 0;
  MethodOptions options;
  DenoiseResult result;  ///< in the part's numbering (part_mesh)
};

/// Denoises each part (part_mesh) with its options and puts the results together: V is the
/// input's with each part's vertices replaced (unreferenced vertices stay), normals likewise per
/// face (empty where no part's method has a normal stage; zero rows for the faces of a part
/// whose method has none, the result's own face normals for faces in no part), iterations and residual those of the first part, seconds, counts,
/// fold repair reports and stage profiles summed. `parts_out` (optional) receives each part's
/// own result. progress reports each part's stages in turn. Throws what denoise() throws.
/// options.size() must equal parts.size() (InvalidParameterError otherwise).
DenoiseResult denoise_parts(const TriMeshRef& mesh, const std::vector<MeshPart>& parts,
                            const std::vector<MethodOptions>& options,
                            const ProgressCallback& progress = {},
                            std::vector<PartResult>* parts_out = nullptr);

}  // namespace meshdenoise
