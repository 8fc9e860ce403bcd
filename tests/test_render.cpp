// `meshdenoise render`: runs the built CLI (MESHDENOISE_CLI_PATH) on small generated meshes and
// checks the images it writes: PNG signature and size, PPM pixels (not blank, shaded, coloured by
// --error-against, changed by the camera), determinism and usage errors. Needs no display: the
// renderer is OSMesa (software OpenGL). Built without it (MESHDENOISE_BUILD_RENDER=OFF), these
// tests skip and one checks that the command says so.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "meshdenoise/io.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/shapes.h"

#include "cli_support.h"

namespace fs = std::filesystem;
using namespace meshdenoise::test;

namespace {

struct Ppm {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  const std::uint8_t* at(int x, int y) const { return &rgb[(std::size_t(y) * width + x) * 3]; }
};

// Binary P6 with maxval 255, as the CLI writes it.
Ppm read_ppm(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::string magic;
  int maxval = 0;
  Ppm img;
  in >> magic >> img.width >> img.height >> maxval;
  in.get();  // the single whitespace byte after the header
  EXPECT_EQ(magic, "P6");
  EXPECT_EQ(maxval, 255);
  img.rgb.resize(std::size_t(img.width) * img.height * 3);
  in.read(reinterpret_cast<char*>(img.rgb.data()), static_cast<std::streamsize>(img.rgb.size()));
  EXPECT_TRUE(in.good()) << "truncated PPM " << p;
  return img;
}

bool is_background(const std::uint8_t* p) { return p[0] > 250 && p[1] > 250 && p[2] > 250; }

double foreground_fraction(const Ppm& img) {
  std::size_t n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) n += !is_background(img.at(x, y));
  return static_cast<double>(n) / (std::size_t(img.width) * img.height);
}

// Pixels that are clearly warm (red/orange/yellow): the error colours, never the bluish grey.
std::size_t warm_pixels(const Ppm& img, int rows) {
  std::size_t n = 0;
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto* p = img.at(x, y);
      n += p[0] > p[2] + 40;
    }
  return n;
}

class Render : public meshdenoise::test::CliTest {
 protected:
  Render() : CliTest("render") {}
  void SetUp() override {
#ifndef MESHDENOISE_HAVE_RENDER
    GTEST_SKIP() << "meshdenoise was built without the renderer (MESHDENOISE_BUILD_RENDER=OFF)";
#endif
    CliTest::SetUp();
    if (IsSkipped()) return;
    // A small CAD-like part and a noisy copy with the same faces.
    const meshdenoise::TriMesh clean = meshdenoise::cad_part(8);
    meshdenoise::NoiseOptions noise;
    noise.level = 0.3;
    meshdenoise::write_mesh(path("clean.obj"), clean);
    meshdenoise::write_mesh(path("noisy.obj"),
                            {meshdenoise::add_noise(clean.V, clean.F, noise), clean.F});
  }
  void ok(const std::string& args) {
    const CliRun r = run(args);
    ASSERT_EQ(r.code, 0) << args << "\n" << r.err;
  }
};

TEST_F(Render, PngHasRequestedSize) {
  ok("render clean.obj -o clean.png --size 160x120 -q");
  const std::string png = read_text(path("clean.png"));
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  auto be32 = [&](std::size_t i) {
    return (std::uint32_t(std::uint8_t(png[i])) << 24) | (std::uint32_t(std::uint8_t(png[i + 1])) << 16) |
           (std::uint32_t(std::uint8_t(png[i + 2])) << 8) | std::uint32_t(std::uint8_t(png[i + 3]));
  };
  EXPECT_EQ(be32(16), 160u);
  EXPECT_EQ(be32(20), 120u);
  EXPECT_EQ(png[24], 8);  // bit depth
  EXPECT_EQ(png[25], 2);  // RGB
}

TEST_F(Render, ImageIsNotBlankAndIsShaded) {
  ok("render clean.obj -o clean.ppm --size 200x150 -q");
  const Ppm img = read_ppm(path("clean.ppm"));
  ASSERT_EQ(img.width, 200);
  ASSERT_EQ(img.height, 150);
  const double fg = foreground_fraction(img);
  EXPECT_GT(fg, 0.15) << "the part should fill a good share of the frame";
  EXPECT_LT(fg, 0.95) << "the background should show around it";
  // Flat shading of a box with a boss: several clearly different grey levels.
  std::set<int> levels;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (!is_background(img.at(x, y))) levels.insert(img.at(x, y)[1] / 16);
  EXPECT_GE(levels.size(), 4u);
  EXPECT_EQ(warm_pixels(img, img.height), 0u) << "plain renders use the bluish grey material";
  // The corners are background (the mesh is framed with a margin).
  EXPECT_TRUE(is_background(img.at(0, 0)));
  EXPECT_TRUE(is_background(img.at(199, 149)));
}

TEST_F(Render, AnyScaleGivesTheSameImage) {
  // GL's floats and fixed clip bounds: the mesh is drawn in units of its box (a 1e-7 mesh came
  // out blank, a 1e39 one failed with an OpenGL error).
  const meshdenoise::TriMesh part = meshdenoise::cad_part(8);
  ok("render clean.obj -o ref.ppm --size 120x90 -q");
  const double ref = foreground_fraction(read_ppm(path("ref.ppm")));
  for (const double scale : {1e-12, 1e-7, 1e20, 1e29}) {
    meshdenoise::write_mesh(path("s.obj"), {(scale * part.V.array() + 2 * scale).matrix(), part.F});
    ok("render s.obj -o s.ppm --size 120x90 -q");
    EXPECT_NEAR(foreground_fraction(read_ppm(path("s.ppm"))), ref, 0.01) << scale;
  }
}

TEST_F(Render, ErrorColouringDiffersFromPlain) {
  ok("render noisy.obj -o plain.ppm --size 200x200 -q");
  ok("render noisy.obj -o error.ppm --size 200x200 --error-against clean.obj -q");
  ok("render clean.obj -o self.ppm --size 200x200 --error-against clean.obj -q");
  const Ppm plain = read_ppm(path("plain.ppm")), error = read_ppm(path("error.ppm")),
            self = read_ppm(path("self.ppm"));
  ASSERT_EQ(error.width, 200);
  ASSERT_EQ(error.height, 200);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < plain.rgb.size(); i += 3)
    differ += std::abs(int(plain.rgb[i]) - int(error.rgb[i])) > 30;
  EXPECT_GT(differ, plain.rgb.size() / 3 / 20) << "error colouring must change many pixels";
  // The mesh area (above the colour bar strip) is warm where the noise tilted the faces; the
  // clean mesh against itself has zero error everywhere and stays neutral.
  const int mesh_rows = 200 - 40;
  EXPECT_GT(warm_pixels(error, mesh_rows), warm_pixels(plain, mesh_rows) + 1000);
  EXPECT_LT(warm_pixels(self, mesh_rows), 50u);
  // The colour bar at the bottom runs through the warm colours in both.
  EXPECT_GT(warm_pixels(self, 200), warm_pixels(self, mesh_rows) + 100);
}

TEST_F(Render, CameraOptionsChangeTheImageAndRepeatRunsAreIdentical) {
  ok("render clean.obj -o a.ppm --size 120x120 -q");
  ok("render clean.obj -o b.ppm --size 120x120 -q");
  ok("render clean.obj -o top.ppm --size 120x120 --view top --up z -q");
  ok("render clean.obj -o zoom.ppm --size 120x120 --zoom 4 --center 0.5,0.5,0.9 -q");
  EXPECT_EQ(read_text(path("a.ppm")), read_text(path("b.ppm"))) << "rendering is deterministic";
  EXPECT_NE(read_text(path("a.ppm")), read_text(path("top.ppm")));
  EXPECT_NE(read_text(path("a.ppm")), read_text(path("zoom.ppm")));
  EXPECT_GT(foreground_fraction(read_ppm(path("zoom.ppm"))), 0.5) << "a zoom into the part";
}

TEST_F(Render, JsonReportsSizeAndError) {
  const CliRun r = run("render noisy.obj -o e.png --size 64x48 --error-against clean.obj --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"width\": 64"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"height\": 48"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"mean_angle_deg\": "), std::string::npos) << r.out;
}

TEST_F(Render, UsageAndRuntimeErrors) {
  auto expect = [&](const std::string& args, int code, const std::string& needle) {
    const CliRun r = run(args);
    EXPECT_EQ(r.code, code) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\n" << r.err;
  };
  expect("render clean.obj -o out.jpg", 2, "unknown image file extension");
  expect("render clean.obj -o out.png --size 10x10", 2, "[16, 4096]");
  expect("render clean.obj -o out.png --size big", 2, "WIDTHxHEIGHT");
  expect("render clean.obj -o out.png --view sideways", 2, "--view");
  expect("render clean.obj -o out.png --center 1,2", 2, "--center");
  expect("render missing.obj -o out.png", 1, "missing.obj");
  meshdenoise::write_mesh(path("other.obj"), meshdenoise::cube(3));
  expect("render clean.obj -o out.png --error-against other.obj", 1, "connectivity");
  EXPECT_FALSE(fs::exists(path("out.png")));
}

class RenderDisabled : public meshdenoise::test::CliTest {
 protected:
  RenderDisabled() : CliTest("render-off") {}
};

TEST_F(RenderDisabled, CommandExplainsTheMissingRenderer) {
#ifdef MESHDENOISE_HAVE_RENDER
  GTEST_SKIP() << "the renderer is built";
#endif
  meshdenoise::write_mesh(path("cube.obj"), meshdenoise::cube(3));
  const CliRun r = run("render cube.obj -o cube.png --size 64x64");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("meshdenoise was built without the renderer (MESHDENOISE_BUILD_RENDER=OFF)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(path("cube.png")));
}

}  // namespace
