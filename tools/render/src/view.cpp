#include "meshdenoise_render/view.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>
#include <utility>

#include "meshdenoise_tools/common.h"

namespace meshdenoise::tools::render {

void parse_view_angles(const std::string& text, ViewSpec& view, const std::string& option) {
  static const std::pair<const char*, std::array<double, 2>> named[] = {
      {"front", {0, 0}}, {"back", {180, 0}}, {"right", {90, 0}}, {"left", {-90, 0}},
      {"top", {0, 90}},  {"bottom", {0, -90}}, {"iso", {30, 20}}};
  for (const auto& [name, angles] : named) {
    if (text == name) {
      view.azimuth = angles[0];
      view.elevation = angles[1];
      return;
    }
  }
  std::istringstream in(text);
  double az = 0, el = 0;
  char comma = 0;
  if (!(in >> az >> comma >> el) || comma != ',' || !(in >> std::ws).eof())
    throw UsageError(option + " '" + text +
                     "': expected AZIMUTH,ELEVATION in degrees or one of front, back, left, "
                     "right, top, bottom, iso");
  view.azimuth = az;
  view.elevation = el;
}

std::array<double, 3> parse_center(const std::string& text, const std::string& option) {
  std::istringstream in(text);
  std::array<double, 3> c{};
  char c1 = 0, c2 = 0;
  if (!(in >> c[0] >> c1 >> c[1] >> c2 >> c[2]) || c1 != ',' || c2 != ',' ||
      !(in >> std::ws).eof())
    throw UsageError(option + " '" + text +
                     "': expected X,Y,Z fractions of the bounding box (0..1 each)");
  return c;
}

void validate_view(const ViewSpec& view, const std::string& option) {
  static const char* axes[] = {"x", "y", "z", "-x", "-y", "-z"};
  if (std::find(std::begin(axes), std::end(axes), view.up) == std::end(axes))
    throw UsageError(option + ": up axis '" + view.up + "' is not one of x, y, z, -x, -y, -z");
  if (!(view.elevation >= -90 && view.elevation <= 90))
    throw UsageError(option + ": elevation " + fmt(view.elevation) + " is outside [-90, 90]");
  if (!std::isfinite(view.azimuth))
    throw UsageError(option + ": azimuth must be finite");
  if (!(view.zoom >= 0.01 && view.zoom <= 1000))
    throw UsageError(option + ": zoom " + fmt(view.zoom) + " is outside [0.01, 1000]");
}

}  // namespace meshdenoise::tools::render
