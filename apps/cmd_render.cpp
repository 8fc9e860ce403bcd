// meshdenoise render IN -o OUT.png: headless flat-shaded picture of a mesh (offscreen OpenGL via
// OSMesa), optionally coloured by the per-face normal angle against a clean reference.
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_common.h"
#include "meshdenoise/errors.h"

#ifdef MESHDENOISE_HAVE_RENDER

#include "meshdenoise/io.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise_render/render_gl.h"
#include "meshdenoise_render/render_image.h"

namespace meshdenoise::cli {

using namespace tools::render;

namespace {

struct RenderArgs {
  std::string input, output, error_against;
  std::string view = "iso", up = "y", center, size = "800x800";
  double zoom = 1, max_error = 20;
  int supersample = 3;
  bool no_colour_bar = false, json = false, quiet = false;
};

std::pair<int, int> parse_size(const std::string& text) {
  std::istringstream in(text);
  int w = 0, h = 0;
  char x = 0;
  if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || !(in >> std::ws).eof())
    throw UsageError("--size '" + text + "': expected WIDTHxHEIGHT in pixels, e.g. 800x600");
  if (w < 16 || h < 16 || w > 4096 || h > 4096)
    throw UsageError("--size '" + text + "': width and height must be in [16, 4096]");
  return {w, h};
}

}  // namespace

Command register_render(CLI::App& parent) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* sub = parent.add_subcommand(
      "render",
      "Render a mesh to a PNG (or PPM) image without a display: flat shading (one normal per "
      "face, to show faceting), orthographic camera, offscreen OpenGL through OSMesa. With "
      "--error-against, faces are coloured by the angle between their normal and the "
      "reference's, with a colour bar.");
  sub->add_option("input", a->input, "Mesh to render (.obj, .off, .ply, .stl)")->required();
  sub->add_option("-o,--output", a->output, "Image file: .png or .ppm")->required();
  sub->add_option("--error-against", a->error_against,
                  "Clean reference with the same faces: colour each face by its normal angle "
                  "error; the camera frames the reference");
  sub->add_option("--max-error", a->max_error,
                  "Angle (degrees) at the top of the colour scale; larger errors saturate")
      ->check(CLI::Range(0.1, 180.0));
  sub->add_option("--view", a->view,
                  "AZIMUTH,ELEVATION in degrees, or front, back, left, right, top, bottom, iso "
                  "(= 30,20)");
  sub->add_option("--up", a->up, "World up axis: x, y, z, -x, -y or -z")
      ->check(CLI::IsMember({"x", "y", "z", "-x", "-y", "-z"}));
  sub->add_option("--zoom", a->zoom, "Magnification (1 shows the whole mesh)")
      ->check(CLI::Range(0.01, 1000.0));
  sub->add_option("--center", a->center,
                  "X,Y,Z: centre of the view as fractions (0..1) of the bounding box; default "
                  "its centre");
  sub->add_option("--size", a->size, "Image size WIDTHxHEIGHT in pixels, each in [16, 4096]");
  sub->add_option("--supersample", a->supersample,
                  "Anti-aliasing: render at this factor and filter down")
      ->check(CLI::Range(1, 4));
  sub->add_flag("--no-colour-bar", a->no_colour_bar, "With --error-against: no colour bar");
  sub->add_flag("--json", a->json, "Print one JSON object on stdout");
  sub->add_flag("-q,--quiet", a->quiet, "No summary");
  sub->footer(
      "Examples:\n"
      "  meshdenoise render denoised.obj -o denoised.png --view 40,25 --size 1024x768\n"
      "  meshdenoise render denoised.obj -o error.png --error-against clean.obj --max-error 15\n"
      "  meshdenoise render bunny.obj -o ear.png --zoom 4 --center 0.3,0.9,0.5");

  auto run = [a]() -> int {
    check_image_extension(a->output);
    const auto [width, height] = parse_size(a->size);
    ViewSpec view;
    parse_view_angles(a->view, view, "--view");
    view.up = a->up;
    view.zoom = a->zoom;
    if (!a->center.empty()) view.center = parse_center(a->center, "--center");
    validate_view(view, "--view");

    const TriMesh mesh = read_mesh(a->input);
    RenderOptions options;
    options.width = width;
    options.height = height;
    options.supersample = a->supersample;
    FrameBox frame = frame_of(mesh.V, mesh.F);
    std::optional<NormalError> error;
    const bool bar = !a->error_against.empty() && !a->no_colour_bar;
    int bar_height = bar ? std::clamp(height / 9, 40, 120) : 0;
    if (bar && height - bar_height < 16) bar_height = 0;

    if (!a->error_against.empty()) {
      const TriMesh clean = read_mesh(a->error_against);
      if (clean.V.rows() != mesh.V.rows() || clean.F.rows() != mesh.F.rows() || clean.F != mesh.F)
        throw MismatchError("render: '" + a->input + "' and reference '" + a->error_against +
                            "' do not share connectivity (same vertices and faces needed)");
      const Eigen::VectorXd theta = face_normal_angles(mesh.V, clean.V, clean.F);
      options.face_colours.resize(theta.size());
      for (Eigen::Index f = 0; f < theta.size(); ++f)
        options.face_colours[f] = error_colour(theta[f] * 180 / M_PI / a->max_error);
      error = normal_error(mesh.V, clean.V, clean.F);
      frame = frame_of(clean.V, clean.F);
    }
    options.height = height - bar_height;
    Image image(width, height);
    blit(image, render_mesh(mesh.V, mesh.F, frame, view, options), 0, 0);
    if (bar_height > 0)
      blit(image, colour_bar(std::min(width, 4 * bar_height + 200), bar_height, a->max_error),
           (width - std::min(width, 4 * bar_height + 200)) / 2, height - bar_height);
    write_image(a->output, image);

    if (a->json) {
      JsonObject j;
      j.add("input", a->input).add("output", a->output).add("width", width)
          .add("height", height).add("faces", static_cast<int>(mesh.F.rows()))
          .add("view_azimuth", view.azimuth).add("view_elevation", view.elevation)
          .add("up", view.up).add("zoom", view.zoom);
      if (error) {
        j.add("error_against", a->error_against).add("max_error_deg", a->max_error)
            .add("msae", error->msae).add("mean_angle_deg", error->mean_angle_deg)
            .add("flipped", error->flipped);
      } else {
        j.add_null("error_against");
      }
      print_json(j);
    } else if (!a->quiet) {
      std::cout << "rendered " << a->input << " -> " << a->output << " (" << width << " x "
                << height << ", view " << fmt(view.azimuth) << "," << fmt(view.elevation)
                << ", up " << view.up << ")";
      if (error)
        std::cout << "\n  coloured by normal angle against " << a->error_against << ": mean "
                  << fmt(error->mean_angle_deg) << " degrees, scale 0.." << fmt(a->max_error)
                  << " degrees";
      if (!fonts_available()) std::cout << "\n  (no DejaVu font found: labels omitted)";
      std::cout << std::endl;
    }
    return 0;
  };
  return {sub, run};
}

}  // namespace meshdenoise::cli

#else  // built with MESHDENOISE_BUILD_RENDER=OFF: the command exists and says why it cannot run

namespace meshdenoise::cli {

Command register_render(CLI::App& parent) {
  CLI::App* sub = parent.add_subcommand(
      "render", "Render a mesh to an image (not available: built without the renderer)");
  sub->allow_extras();
  return {sub, []() -> int {
            throw Error("meshdenoise was built without the renderer (MESHDENOISE_BUILD_RENDER=OFF)");
          }};
}

}  // namespace meshdenoise::cli

#endif
