// RGB images for `meshdenoise render` and the benchmark's comparison sheets: PNG (libpng) and PPM
// output, text through FreeType (DejaVu Sans from Debian's fonts-dejavu-core), compositing, the
// angular-error colour map and its colour bar. Rendering of meshes is in render_gl.h.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace meshdenoise::tools::render {

using Rgb = std::array<std::uint8_t, 3>;

inline constexpr Rgb kWhite{255, 255, 255};
inline constexpr Rgb kBlack{0, 0, 0};
inline constexpr Rgb kDarkGrey{60, 60, 60};

/// 8-bit RGB image, rows top to bottom.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  ///< width * height * 3

  Image() = default;
  Image(int w, int h, Rgb fill = kWhite);
  std::uint8_t* at(int x, int y) { return &pixels[(static_cast<std::size_t>(y) * width + x) * 3]; }
  const std::uint8_t* at(int x, int y) const {
    return &pixels[(static_cast<std::size_t>(y) * width + x) * 3];
  }
};

/// Writes PNG (.png) or binary PPM (.ppm) by extension, atomically (temporary file, rename).
/// Throws IoError naming the file.
void write_image(const std::string& path, const Image& image);

/// Throws UsageError unless the extension is .png or .ppm.
void check_image_extension(const std::string& path, std::string_view option = "-o");

/// Box-filter downsampling by an integer factor (supersampling anti-aliasing).
Image downsample(const Image& image, int factor);

/// Copies src into dst with its top-left corner at (x, y), clipped.
void blit(Image& dst, const Image& src, int x, int y);
void fill_rect(Image& image, int x, int y, int w, int h, Rgb colour);
/// One-pixel-wide (or `thickness`) rectangle outline.
void draw_rect(Image& image, int x, int y, int w, int h, Rgb colour, int thickness = 1);

/// Text in DejaVu Sans at `pixels` height, baseline at y, starting at x (UTF-8; ASCII, degree,
/// plus-minus, superscript two and middle dot are in the font). Returns the advance in pixels.
/// Without a usable font file nothing is drawn and 0 is returned (fonts_available() says so).
int draw_text(Image& image, int x, int y, std::string_view text, int pixels, Rgb colour = kBlack,
              bool bold = false);
/// Width in pixels draw_text would use.
int text_width(std::string_view text, int pixels, bool bold = false);
/// True when the font files were found.
bool fonts_available();

/// Colour of an angular error t in [0, 1] of the colour bar's range (values outside are clamped):
/// light grey at 0 through yellow, orange and red to dark red at 1.
std::array<float, 3> error_colour(double t);

/// Horizontal colour bar with ticks from 0 to max_degrees and a caption, sized w x h.
Image colour_bar(int w, int h, double max_degrees);

}  // namespace meshdenoise::tools::render
