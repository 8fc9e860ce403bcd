// The locality order (src/reorder.h) on a mesh large enough for the radix sort to split its
// keys over two threads: the same order on one and two threads, and idempotent (the reordered
// mesh is in locality order and orders to the identity).
#include <gtest/gtest.h>

#include <numeric>
#include <vector>

#include "meshdenoise/shapes.h"
#include "test_support.h"

#include "../src/reorder.h"

using namespace meshdenoise;


TEST(LocalityOrder, SameOnOneAndTwoThreadsAndIdempotent) {
  const TriMesh m = test::shuffled(icosphere(7), 5);  // 327,680 faces: two chunks of the radix sort
  ASSERT_GE(m.F.rows(), 1 << 18);
  ASSERT_FALSE(detail::in_locality_order(m.V, m.F));
  detail::MeshOrder one, two;
  {
    test::ScopedThreads t(1);
    one = detail::locality_order(m.V, m.F);
  }
  {
    test::ScopedThreads t(2);
    two = detail::locality_order(m.V, m.F);
  }
  EXPECT_EQ(one.face_order, two.face_order);
  EXPECT_EQ(one.vertex_order, two.vertex_order);
  EXPECT_EQ(one.vertex_rank, two.vertex_rank);

  const Vertices V = detail::reorder_vertices(m.V, two);
  const Faces F = detail::reorder_faces(m.F, two);
  EXPECT_TRUE(detail::in_locality_order(V, F));
  const detail::MeshOrder again = detail::locality_order(V, F);
  std::vector<int> identity_f(static_cast<size_t>(F.rows())), identity_v(static_cast<size_t>(V.rows()));
  std::iota(identity_f.begin(), identity_f.end(), 0);
  std::iota(identity_v.begin(), identity_v.end(), 0);
  EXPECT_EQ(again.face_order, identity_f);
  EXPECT_EQ(again.vertex_order, identity_v);
  // And back: the inverse maps return the input's rows.
  EXPECT_EQ(detail::vertices_to_input_order(V, two), m.V);
}
