// Internals of mesh.cpp that topology.cpp shares.
#pragma once

#include "meshdenoise/mesh.h"

namespace meshdenoise::detail {

/// Faces whose area is not above `area` (NaN areas included): count_degenerate_faces' test.
int count_faces_of_area_at_most(const VerticesRef& V, const FacesRef& F, double area);

}  // namespace meshdenoise::detail
