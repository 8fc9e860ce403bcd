// Camera of a render: pure data and its parsing, without OpenGL, so that the benchmark harness
// reads a manifest's `view` lines whether or not the renderer is built.
#pragma once

#include <array>
#include <optional>
#include <string>

namespace meshdenoise::tools::render {

/// Where the camera looks from. Angles in degrees.
struct ViewSpec {
  double azimuth = 30;    ///< around the up axis; 0 looks at the front, 90 from the right
  double elevation = 20;  ///< above the horizontal plane, in [-90, 90]
  /// World up axis: "x", "y", "z", "-x", "-y", "-z". Azimuth 0 looks from +z for up x or y
  /// (either sign), from -y for up z and from +y for up -z.
  std::string up = "y";
  double zoom = 1;  ///< magnification, >= 1 for a detail view
  /// Centre of the view as fractions of the frame box along x, y, z (default: box centre).
  std::optional<std::array<double, 3>> center;
};

/// "front", "back", "left", "right", "top", "bottom", "iso" or "AZ,EL" (degrees), into `view`
/// (keeps up/zoom/center). Throws UsageError naming the option.
void parse_view_angles(const std::string& text, ViewSpec& view, const std::string& option);
/// "X,Y,Z" fractions of the frame box. Throws UsageError.
std::array<double, 3> parse_center(const std::string& text, const std::string& option);
/// Throws UsageError for an unknown up axis, an elevation outside [-90, 90] or zoom < 0.01.
void validate_view(const ViewSpec& view, const std::string& option);

}  // namespace meshdenoise::tools::render
