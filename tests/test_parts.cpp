#include <gtest/gtest.h>

#include <algorithm>

#include "meshdenoise/aso.h"
#include "meshdenoise/choose_options.h"
#include "meshdenoise/denoise.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/parts.h"

#include "test_support.h"

using namespace meshdenoise;

namespace {
// The meshes side by side in one mesh (vertices and faces in order), each scaled and moved.
TriMesh joined(const std::vector<std::pair<TriMesh, double>>& pieces) {
  TriMesh m;
  Eigen::Index nv = 0, nf = 0;
  for (const auto& [p, s] : pieces) nv += p.V.rows(), nf += p.F.rows();
  m.V.resize(nv, 3);
  m.F.resize(nf, 3);
  nv = nf = 0;
  double x = 0;
  for (const auto& [p, s] : pieces) {
    m.V.middleRows(nv, p.V.rows()) = (s * p.V).rowwise() + Eigen::RowVector3d(x, 0, 0);
    m.F.middleRows(nf, p.F.rows()) = p.F.array() + static_cast<int>(nv);
    x += 3 * s + 1;
    nv += p.V.rows(), nf += p.F.rows();
  }
  return m;
}

std::vector<int> range(int begin, int end) {
  std::vector<int> r;
  for (int i = begin; i < end; ++i) r.push_back(i);
  return r;
}
}  // namespace

TEST(ScaleParts, OneScaleIsOnePartOfEverything) {
  const TriMesh s = icosphere(2);  // 162 vertices, 320 faces
  // Two components 3x apart: within kScalePartSpread, one part.
  const TriMesh m = joined({{s, 1.0}, {s, 1.0 / 3}});
  const std::vector<MeshPart> parts = scale_parts(m);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].faces, range(0, 640));
  EXPECT_EQ(parts[0].vertices, range(0, 324));
}

TEST(ScaleParts, GroupsByScaleAndPlacesSmallPieces) {
  const TriMesh big = icosphere(3), mid = icosphere(2);  // 1280 and 320 faces
  TriMesh tet;  // 4 faces: too small to count, joins the scale nearest its own
  tet.V.resize(4, 3);
  tet.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  tet.F.resize(4, 3);
  tet.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  // Scales 1 and 0.5 (one group: mean edge lengths within 4x) and 0.01; the tetrahedron at 0.002.
  TriMesh m = joined({{big, 0.01}, {big, 1.0}, {mid, 0.5}, {tet, 0.002}});
  m.V.conservativeResize(m.V.rows() + 1, 3);  // an unreferenced vertex
  m.V.row(m.V.rows() - 1) << 7, 7, 7;
  const int nb = static_cast<int>(big.V.rows()), nm = static_cast<int>(mid.V.rows());
  const std::vector<MeshPart> parts = scale_parts(m);
  ASSERT_EQ(parts.size(), 2u);
  // Largest first: the sphere at 1 with the one at 0.5.
  EXPECT_EQ(parts[0].faces, range(1280, 1280 + 1280 + 320));
  EXPECT_EQ(parts[0].vertices, range(nb, 2 * nb + nm));
  std::vector<int> small_faces = range(0, 1280), small_vertices = range(0, nb);
  for (int f = 2880; f < 2884; ++f) small_faces.push_back(f);
  for (int v = 2 * nb + nm; v < 2 * nb + nm + 4; ++v) small_vertices.push_back(v);
  EXPECT_EQ(parts[1].faces, small_faces);
  EXPECT_EQ(parts[1].vertices, small_vertices);  // the unreferenced vertex is in neither
  const TriMesh p1 = part_mesh(m, parts[1]);
  EXPECT_TRUE(p1.F.topRows(1280) == big.F);
  EXPECT_TRUE(Faces(p1.F.bottomRows(4)) == Faces(tet.F.array() + nb));
}

TEST(ScaleParts, ComponentsJoinedAtAVertexStayTogether) {
  const TriMesh s = icosphere(2);
  TriMesh m = joined({{s, 1.0}, {s, 0.05}});
  // Weld the small sphere's first vertex onto the large one's first: one point in common.
  const int off = static_cast<int>(s.V.rows());
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (m.F(f, k) == off) m.F(f, k) = 0;
  m.V.row(off) = m.V.row(0);
  EXPECT_EQ(scale_parts(m).size(), 1u);
}

TEST(DenoiseParts, EachPartAsIfAloneAndTheRestUnchanged) {
  const TriMesh a = test::with_noise(icosphere(3), 1, 0.3), b = test::with_noise(icosphere(2), 2, 0.3);
  TriMesh m = joined({{a, 1.0}, {b, 0.01}});
  m.V.conservativeResize(m.V.rows() + 1, 3);
  m.V.row(m.V.rows() - 1) << 7, 7, 7;
  const std::vector<MeshPart> parts = scale_parts(m);
  ASSERT_EQ(parts.size(), 2u);
  const MethodOptions aso = method_defaults("aso"), bnf = method_defaults("bnf-global");
  std::vector<PartResult> each;
  const DenoiseResult r = denoise_parts(m, parts, {aso, bnf}, {}, &each);
  const DenoiseResult alone_a = denoise(a, aso);
  ASSERT_EQ(each.size(), 2u);
  EXPECT_EQ(each[0].faces, a.F.rows());
  EXPECT_TRUE(r.V.topRows(a.V.rows()) == alone_a.V);  // bit for bit
  EXPECT_TRUE(r.normals.topRows(a.F.rows()) == alone_a.normals);
  EXPECT_EQ(r.iterations, alone_a.iterations);
  const TriMesh small = part_mesh(m, parts[1]);
  const DenoiseResult alone_b = denoise(small, bnf);
  EXPECT_TRUE(r.V.middleRows(a.V.rows(), b.V.rows()) == alone_b.V);
  EXPECT_TRUE(r.V.row(r.V.rows() - 1) == Eigen::RowVector3d(7, 7, 7));
  EXPECT_DOUBLE_EQ(r.seconds, each[0].result.seconds + each[1].result.seconds);
  EXPECT_THROW(denoise_parts(m, parts, {aso}), InvalidParameterError);
}

TEST(FarVertices, SpikesAreHeldOutAndTheRestIsDenoisedAsWithoutThem) {
  TriMesh m = test::with_noise(icosphere(3), 2, 0.3);
  m.V.row(7) *= 1e4;  // a stray point joined into the surface: its faces are huge
  const std::vector<char> far = far_vertex_flags(m.V, m.F);
  ASSERT_EQ(std::count(far.begin(), far.end(), 1), 1);
  ASSERT_TRUE(far[7]);
  const MeshPart near = near_part(m, far);
  const TriMesh part = part_mesh(m, near);
  const int held = static_cast<int>(m.F.rows() - part.F.rows());
  ASSERT_EQ(held, 5);  // the faces around an icosphere corner
  ASSERT_EQ(part.V.rows(), m.V.rows() - 1);
  for (const char* method : {"aso", "rhm", "bnf-global", "l0"}) {
    const DenoiseResult r = denoise(m, method_defaults(method));
    const DenoiseResult alone = denoise(part, method_defaults(method));
    for (size_t i = 0; i < near.vertices.size(); ++i)
      ASSERT_EQ(r.V.row(near.vertices[i]), alone.V.row(static_cast<Eigen::Index>(i))) << method;
    EXPECT_EQ(r.V.row(7), m.V.row(7)) << method;  // the spike stays where it was
    EXPECT_EQ(r.far_vertices, 1) << method;
    EXPECT_EQ(r.held_out_faces, held) << method;
    EXPECT_EQ(r.boundary_edges, 0) << method;  // the whole input's counts, not the part's
    EXPECT_EQ(r.components, 1) << method;
    EXPECT_EQ(alone.boundary_edges, held) << method;  // the hole around the spike
    if (alone.normals.rows() > 0) {
      const Vectors own = face_normals(r.V, m.F);
      std::vector<char> kept(static_cast<size_t>(m.F.rows()), 0);
      for (size_t i = 0; i < near.faces.size(); ++i) {
        kept[static_cast<size_t>(near.faces[i])] = 1;
        ASSERT_EQ(r.normals.row(near.faces[i]), alone.normals.row(static_cast<Eigen::Index>(i)));
      }
      for (Eigen::Index f = 0; f < m.F.rows(); ++f)
        if (!kept[static_cast<size_t>(f)]) EXPECT_EQ(r.normals.row(f), own.row(f)) << method;
    }
  }
  // So are auto's choice and the paper-unit alpha reported beside it.
  EXPECT_EQ(alpha_bbox_equivalent(4, m.V, m.F), alpha_bbox_equivalent(4, part.V, part.F));
  const AutoChoice c = choose_options(m.V, m.F), c_alone = choose_options(part.V, part.F);
  EXPECT_EQ(c.reason, c_alone.reason);
  EXPECT_EQ(c.estimate.noise_level, c_alone.estimate.noise_level);
  // Without far vertices nothing is held out.
  const DenoiseResult plain = denoise(part, method_defaults("aso"));
  EXPECT_EQ(plain.far_vertices, 0);
  EXPECT_EQ(plain.held_out_faces, 0);
}

TEST(Denoise, AMeshWithNoProperFaceIsAnError) {
  // As the readers refuse such a file; md.denoise had returned the input unchanged.
  TriMesh line{Vertices(3, 3), Faces(1, 3)};
  line.V << 0, 0, 0, 1, 0, 0, 2, 0, 0;  // collinear: zero area
  line.F << 0, 1, 2;
  for (const char* method : {"aso", "rhm", "l0", "bnf-local", "tv"})
    EXPECT_THROW(denoise(line, method_defaults(method)), InvalidMeshError) << method;
  TriMesh tiny = icosphere(1);
  tiny.V *= 1e-100;
  try {
    denoise(tiny, method_defaults("rhm"));
    ADD_FAILURE() << "no error";
  } catch (const InvalidMeshError& e) {
    EXPECT_NE(std::string(e.what()).find("face areas underflow"), std::string::npos) << e.what();
  }
}

TEST(FarVertices, NothingIsHeldOutWhenTheRestHasNoProperFace) {
  // Face 0 is collinear; face 1, the only proper one, uses the far vertex 3.
  TriMesh m{Vertices(4, 3), Faces(2, 3)};
  m.V << 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1e4, 0;
  m.F << 0, 1, 2, 0, 1, 3;
  ASSERT_EQ(count_far_vertices(m.V, m.F), 1);
  const DenoiseResult r = denoise(m, method_defaults("bnf-local"));
  EXPECT_EQ(r.far_vertices, 1);
  EXPECT_EQ(r.held_out_faces, 0);
  EXPECT_TRUE(r.V.allFinite());
}
