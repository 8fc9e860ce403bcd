// Headless flat-shaded mesh rendering through offscreen OpenGL (Mesa's OSMesa, pure software, no
// display needed). Orthographic camera around a frame box, so that every panel of a comparison
// sheet shows the same region and a zoom rectangle maps exactly onto the full view.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "meshdenoise/mesh.h"
#include "meshdenoise_render/render_image.h"
#include "meshdenoise_render/view.h"

namespace meshdenoise::tools::render {

/// Axis-aligned box that defines the camera (usually the clean mesh's bounding box).
struct FrameBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Ones();
};
FrameBox frame_of(const Vertices& V, const Faces& F);

struct RenderOptions {
  int width = 800, height = 800;
  int supersample = 3;  ///< rendered at this factor and box-filtered down (anti-aliasing)
  /// Per-face RGB in [0, 1] (#F entries), or empty for the plain material colour.
  std::vector<std::array<float, 3>> face_colours;
  std::array<float, 3> base_colour{0.74f, 0.77f, 0.84f};
};

/// Flat-shaded render (one normal per face, two-sided lighting, white background).
/// Throws Error if no OSMesa context can be created.
Image render_mesh(const Vertices& V, const Faces& F, const FrameBox& frame, const ViewSpec& view,
                  const RenderOptions& options);

/// Pixel rectangle (x, y, w, h) that the view `detail` covers inside a render of `full` of the
/// same frame and image size (the zoom box drawn on full views).
std::array<int, 4> detail_rectangle(const FrameBox& frame, const ViewSpec& full,
                                    const ViewSpec& detail, int width, int height);

}  // namespace meshdenoise::tools::render
