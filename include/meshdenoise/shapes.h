// Procedural test shapes: exact, deterministic meshes for tests, benchmarks and the CLI's built-in
// default input. Every closed shape is welded (shared vertices have one index), manifold,
// consistently wound counter-clockwise seen from outside (outward normals) and one component.
#pragma once

#include "meshdenoise/mesh.h"
#include "meshdenoise/topology.h"

namespace meshdenoise {

/// Flat square grid in the plane z = 0 covering [-size/2, size/2]^2, centred at the origin: n x n
/// quads, each split along its (i, j)-(i+1, j+1) diagonal. Normals +z. Open surface with 4n
/// boundary edges. (n+1)^2 vertices, 2 n^2 faces; vertex (i, j) (i along x, j along y) has index
/// j (n+1) + i. n in [1, 4000], size in (0, 1e12]. Throws InvalidParameterError.
TriMesh plane_grid(int n, double size = 1.0);

/// Closed cube [-0.5, 0.5]^3 (edge length 1, centred at the origin), each of the six faces an
/// n x n grid of split quads. 6 n^2 + 2 vertices, 12 n^2 faces. n in [1, 1000].
TriMesh cube(int n);

/// Unit sphere (radius 1, centred at the origin): a regular icosahedron whose faces are split
/// into four `subdivisions` times, new vertices projected onto the sphere. 10 4^s + 2 vertices,
/// 20 4^s faces (s = 5: 10242 / 20480). subdivisions in [0, 9].
TriMesh icosphere(int subdivisions);

/// CAD-like part with sharp and smooth features, the CLI's default demo input: a box
/// [-1, 1] x [-1, 1] x [0, 0.6] carrying a cylindrical boss of radius 0.5 on its top face, axis
/// z, up to z = 1.1 with a flat top. Sharp features: the box's twelve straight edges and eight
/// corners (convex, 90 degrees), the concave circle where the boss meets the box (90 degrees),
/// the convex circle at the boss's top rim; smooth curved region: the boss's side. Closed, genus
/// 0, outward. Triangles are roughly uniform with edge length about 2 / resolution (grids on the
/// box's bottom and sides, concentric rings on the top face and the boss). resolution = segments
/// per box edge along x and y, in [4, 1000]; the default 40 gives 6029 vertices / 12054 faces (20: 3002 faces, 60: 27084).
TriMesh cad_part(int resolution = 40);

/// 1-to-4 midpoint subdivision of any triangle mesh: the midpoint of unique edge e (edges in
/// build_topology's order) becomes vertex #V + e; face f (a, b, c) becomes faces 4f .. 4f+3:
/// (a, ab, ca), (b, bc, ab), (c, ca, bc), (bc, ca, ab). #V + #E vertices, 4 #F faces; the surface
/// and the winding are unchanged. Throws InvalidMeshError for an invalid mesh.
TriMesh subdivide_midpoint(const TriMesh& mesh);

/// The first `faces` faces (fewer in a smaller component) reached by a breadth-first walk over
/// shared vertices from face `seed`, in that order, with their vertices reindexed by first use.
/// topo: build_topology(F, #V). For trying settings on part of a large mesh.
TriMesh connected_patch(const VerticesRef& V, const FacesRef& F, const Topology& topo, int seed,
                        int faces);

}  // namespace meshdenoise
