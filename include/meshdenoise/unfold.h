// Fold repair (an extension; docs/methods/unfold.md): a face whose normal points against the
// area-weighted vertex normal at each of its three corners is folded over its neighbours in
// their tangent plane. Noise with a tangential component (random directions, scanner jitter)
// makes such faces; moving vertices along normals, as every vertex update here does, cannot
// turn them back, and each one costs up to pi^2 rad^2 of MSAE.
#pragma once

#include <array>
#include <string_view>
#include <vector>

#include "meshdenoise/enum_names.h"
#include "meshdenoise/mesh.h"
#include "meshdenoise/parameters.h"
#include "meshdenoise/topology.h"

namespace meshdenoise {

enum class UnfoldMode {
  Off,     ///< the methods as published
  Output,  ///< repair the folds of the method's result
  Both,    ///< repair the input's folds before the method, then the result's
  New,     ///< repair the folds of the result that the input did not have
};

template <>
struct EnumNames<UnfoldMode> {
  static constexpr std::array<std::string_view, 4> names{"off", "output", "both", "new"};
};

/// Applied by denoise() around the method; the stage functions (aso_filter_normals, ...,
/// update_vertices) ignore it.
struct UnfoldOptions {
  UnfoldMode mode = UnfoldMode::Off;

  /// Repair rounds at most; each moves the free corners of the faces still folded.
  static constexpr int kMaxRounds = 10;

  static const std::vector<Parameter<UnfoldOptions>>& parameters();
  void validate() const {}
};

inline const std::vector<Parameter<UnfoldOptions>>& UnfoldOptions::parameters() {
  using O = UnfoldOptions;
  static const std::vector<Parameter<O>> table{
      parameter(&O::mode,
                {.name = "unfold",
                 .doc = "repair of faces folded over their neighbours (normal against the vertex "
                        "normals at all three corners): off; output: after the method; both: "
                        "also on the input before it; new: after the method, only the folds the "
                        "input did not have (an extension, docs/methods/unfold.md)"}),
  };
  return table;
}

struct UnfoldReport {
  int folded_before = 0;  ///< folded faces found at the start
  int folded_after = 0;   ///< folded faces left at the end
  int moved_vertices = 0; ///< vertex moves (non-zero steps), summed over the rounds
  int rounds = 0;         ///< rounds that moved a vertex
};

/// Faces of (V, F) folded over their neighbours: c_f . m_i < 0 for each corner i of f, with c_f
/// the face's cross product and m_i the sum of c_g over the faces g at vertex i. Returns #F
/// flags (1 folded). F consistently wound (orient_consistently: a face wound against its
/// neighbours reads as folded), topo = build_topology(F, #V). Throws InvalidMeshError for
/// non-finite V.
std::vector<char> folded_faces(const VerticesRef& V, const FacesRef& F, const Topology& topo);
/// How many faces folded_faces() flags (what `info` reports).
int count_folded_faces(const VerticesRef& V, const FacesRef& F, const Topology& topo);

/// Moves each corner of every folded face, in rounds, to the centroid of its ring (the mean of
/// the other two corners of its faces) projected onto its tangent plane (normal m_i), all
/// corners of a round at once, until no face is folded or after kMaxRounds rounds. Vertices on
/// a boundary or non-manifold edge stay. F and topo as for folded_faces(); denoise() applies it
/// as the method's `unfold` option says, the stage functions ignore that option. V (#V x 3) is
/// changed in place; a mesh without folded faces is left bit for bit (non-finite V: throws
/// InvalidMeshError). Its sums run in a canonical order, so the result depends neither
/// on the thread count nor on the numbering (the same bits for any permutation of the rows of V
/// and F that keeps each face's corners in order): unfold() on the caller's mesh gives what
/// denoise() gets on its renumbered copy.
UnfoldReport unfold(Vertices& V, const FacesRef& F, const Topology& topo);
/// The same, leaving the faces flagged in `keep` (#F flags, or empty: none kept) as they are:
/// they neither count as folded nor have their corners moved for their own sake (a corner shared
/// with a fold that is not kept still moves). denoise()'s `unfold new` keeps the input's folds.
/// Throws InvalidParameterError when keep is neither empty nor #F long.
UnfoldReport unfold(Vertices& V, const FacesRef& F, const Topology& topo,
                    const std::vector<char>& keep);

}  // namespace meshdenoise
