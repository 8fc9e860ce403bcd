#include "meshdenoise_render/render_image.h"

#include <ft2build.h>
#include FT_FREETYPE_H
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

#include "meshdenoise/errors.h"
#include "meshdenoise_tools/common.h"

namespace meshdenoise::tools::render {

Image::Image(int w, int h, Rgb fill) : width(w), height(h), pixels(std::size_t(w) * h * 3) {
  for (std::size_t i = 0; i < pixels.size(); i += 3) {
    pixels[i] = fill[0];
    pixels[i + 1] = fill[1];
    pixels[i + 2] = fill[2];
  }
}

// ---------------------------------------------------------------------------------- file output

namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

void write_png_file(const std::string& tmp, const std::string& path, const Image& image) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&png, tmp.c_str(), 0, image.pixels.data(), image.width * 3,
                               nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw IoError("cannot write '" + path + "': " + message);
  }
}

void write_ppm_file(const std::string& tmp, const std::string& path, const Image& image) {
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw IoError("cannot write '" + path + "': cannot create a file in its folder");
  std::fprintf(f, "P6\n%d %d\n255\n", image.width, image.height);
  const bool ok = std::fwrite(image.pixels.data(), 1, image.pixels.size(), f) == image.pixels.size();
  if (std::fclose(f) != 0 || !ok) throw IoError("cannot write '" + path + "': write failed");
}

}  // namespace

void check_image_extension(const std::string& path, std::string_view option) {
  const std::string ext = lower_extension(path);
  if (ext != ".png" && ext != ".ppm")
    throw UsageError(std::string(option) + " '" + path +
                     "': unknown image file extension (use .png or .ppm)");
}

void write_image(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0)
    throw IoError("cannot write '" + path + "': empty image");
  const std::filesystem::path p(path);
  const std::string tmp =
      (p.parent_path() / ("." + p.filename().string() + ".tmp" + std::to_string(::getpid())))
          .string();
  try {
    if (lower_extension(path) == ".ppm")
      write_ppm_file(tmp, path, image);
    else
      write_png_file(tmp, path, image);
    std::filesystem::rename(tmp, path);
  } catch (const std::filesystem::filesystem_error& e) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw IoError("cannot write '" + path + "': " + e.code().message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
}

// ---------------------------------------------------------------------------------- compositing

Image downsample(const Image& image, int factor) {
  if (factor <= 1) return image;
  Image out(image.width / factor, image.height / factor);
  const int n = factor * factor;
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      int sum[3] = {0, 0, 0};
      for (int dy = 0; dy < factor; ++dy)
        for (int dx = 0; dx < factor; ++dx) {
          const std::uint8_t* p = image.at(x * factor + dx, y * factor + dy);
          sum[0] += p[0];
          sum[1] += p[1];
          sum[2] += p[2];
        }
      std::uint8_t* q = out.at(x, y);
      for (int c = 0; c < 3; ++c) q[c] = static_cast<std::uint8_t>((sum[c] + n / 2) / n);
    }
  }
  return out;
}

void blit(Image& dst, const Image& src, int x0, int y0) {
  for (int y = std::max(0, -y0); y < src.height && y0 + y < dst.height; ++y) {
    const int xs = std::max(0, -x0);
    const int xe = std::min(src.width, dst.width - x0);
    if (xe <= xs) continue;
    std::copy(src.at(xs, y), src.at(xs, y) + 3 * (xe - xs), dst.at(x0 + xs, y0 + y));
  }
}

void fill_rect(Image& image, int x0, int y0, int w, int h, Rgb colour) {
  for (int y = std::max(0, y0); y < std::min(image.height, y0 + h); ++y)
    for (int x = std::max(0, x0); x < std::min(image.width, x0 + w); ++x) {
      std::uint8_t* p = image.at(x, y);
      p[0] = colour[0];
      p[1] = colour[1];
      p[2] = colour[2];
    }
}

void draw_rect(Image& image, int x, int y, int w, int h, Rgb colour, int t) {
  fill_rect(image, x, y, w, t, colour);
  fill_rect(image, x, y + h - t, w, t, colour);
  fill_rect(image, x, y, t, h, colour);
  fill_rect(image, x + w - t, y, t, h, colour);
}

// ----------------------------------------------------------------------------------------- text

namespace {

// The fonts of Debian's fonts-dejavu-core (scripts/install-deps.sh installs it).
constexpr const char* kFontDirs[] = {"/usr/share/fonts/truetype/dejavu/",
                                     "/usr/share/fonts/dejavu/",
                                     "/usr/local/share/fonts/"};

class Fonts {
 public:
  static Fonts& get() {
    static Fonts fonts;
    return fonts;
  }
  // nullptr when the font is missing. Faces are used from one thread at a time (mutex).
  FT_Face face(bool bold) { return bold ? (bold_ ? bold_ : regular_) : regular_; }
  std::mutex mutex;

 private:
  Fonts() {
    if (FT_Init_FreeType(&library_) != 0) return;
    regular_ = open("DejaVuSans.ttf");
    bold_ = open("DejaVuSans-Bold.ttf");
  }
  ~Fonts() {
    if (regular_) FT_Done_Face(regular_);
    if (bold_) FT_Done_Face(bold_);
    if (library_) FT_Done_FreeType(library_);
  }
  FT_Face open(const char* name) {
    for (const char* dir : kFontDirs) {
      FT_Face face = nullptr;
      if (FT_New_Face(library_, (std::string(dir) + name).c_str(), 0, &face) == 0) return face;
    }
    return nullptr;
  }
  FT_Library library_ = nullptr;
  FT_Face regular_ = nullptr, bold_ = nullptr;
};

// UTF-8 to code points; invalid bytes become '?'.
std::vector<char32_t> decode_utf8(std::string_view s) {
  std::vector<char32_t> out;
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    int extra = c < 0x80 ? 0 : (c >> 5) == 6 ? 1 : (c >> 4) == 14 ? 2 : (c >> 3) == 30 ? 3 : -1;
    if (extra < 0 || (extra > 0 && i + extra >= s.size())) {
      out.push_back('?');
      ++i;
      continue;
    }
    char32_t cp = extra == 0 ? c : (c & (0x3f >> extra));
    for (int k = 1; k <= extra; ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3f);
    out.push_back(cp);
    i += extra + 1;
  }
  return out;
}

int render_text(Image* image, int x, int y, std::string_view text, int pixels, Rgb colour,
                bool bold) {
  Fonts& fonts = Fonts::get();
  std::lock_guard<std::mutex> lock(fonts.mutex);
  FT_Face face = fonts.face(bold);
  if (!face || FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(pixels)) != 0) return 0;
  int pen = x;
  for (const char32_t cp : decode_utf8(text)) {
    if (FT_Load_Char(face, cp, image ? FT_LOAD_RENDER : FT_LOAD_DEFAULT) != 0) continue;
    const FT_GlyphSlot g = face->glyph;
    if (image) {
      const FT_Bitmap& bm = g->bitmap;
      for (unsigned r = 0; r < bm.rows; ++r) {
        const int py = y - g->bitmap_top + static_cast<int>(r);
        if (py < 0 || py >= image->height) continue;
        for (unsigned c = 0; c < bm.width; ++c) {
          const int px = pen + g->bitmap_left + static_cast<int>(c);
          if (px < 0 || px >= image->width) continue;
          const int a = bm.buffer[r * bm.pitch + c];
          std::uint8_t* p = image->at(px, py);
          for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>((p[k] * (255 - a) + colour[k] * a) / 255);
        }
      }
    }
    pen += static_cast<int>(g->advance.x >> 6);
  }
  return pen - x;
}

}  // namespace

int draw_text(Image& image, int x, int y, std::string_view text, int pixels, Rgb colour,
              bool bold) {
  return render_text(&image, x, y, text, pixels, colour, bold);
}

int text_width(std::string_view text, int pixels, bool bold) {
  return render_text(nullptr, 0, 0, text, pixels, kBlack, bold);
}

bool fonts_available() { return Fonts::get().face(false) != nullptr; }

// ----------------------------------------------------------------------------------- colour map

std::array<float, 3> error_colour(double t) {
  // Light grey for "no error" keeps the shape readable; then a hot ramp. Chosen by eye.
  static constexpr float stops[][3] = {{0.86f, 0.87f, 0.90f}, {0.98f, 0.85f, 0.35f},
                                       {0.96f, 0.50f, 0.12f}, {0.80f, 0.12f, 0.10f},
                                       {0.38f, 0.02f, 0.10f}};
  constexpr int n = 5;
  if (!(t > 0)) t = 0;  // also NaN
  if (t > 1) t = 1;
  const double s = t * (n - 1);
  const int i = std::min(static_cast<int>(s), n - 2);
  const float f = static_cast<float>(s - i);
  return {stops[i][0] + f * (stops[i + 1][0] - stops[i][0]),
          stops[i][1] + f * (stops[i + 1][1] - stops[i][1]),
          stops[i][2] + f * (stops[i + 1][2] - stops[i][2])};
}

Image colour_bar(int w, int h, double max_degrees) {
  Image bar(w, h);
  const int font = std::max(9, h / 4);
  const int margin = std::max(8, w / 20);
  const int bar_y = font + 6, bar_h = std::max(6, h / 4);
  const int bar_w = w - 2 * margin;
  for (int x = 0; x < bar_w; ++x) {
    const auto c = error_colour(static_cast<double>(x) / std::max(1, bar_w - 1));
    fill_rect(bar, margin + x, bar_y, 1, bar_h,
              {static_cast<std::uint8_t>(c[0] * 255), static_cast<std::uint8_t>(c[1] * 255),
               static_cast<std::uint8_t>(c[2] * 255)});
  }
  draw_rect(bar, margin - 1, bar_y - 1, bar_w + 2, bar_h + 2, kDarkGrey);
  const std::string caption = "face normal error vs ground truth";
  int caption_px = font;
  while (caption_px > 8 && text_width(caption, caption_px) > w - margin) --caption_px;
  draw_text(bar, margin, font, caption, caption_px, kDarkGrey);
  // Ticks at "nice" steps so that there are about five labels.
  double step = max_degrees / 5;
  const double mag = std::pow(10.0, std::floor(std::log10(step)));
  step = step / mag < 1.5 ? mag : step / mag < 3.5 ? 2 * mag : step / mag < 7.5 ? 5 * mag : 10 * mag;
  for (double v = 0; v <= max_degrees * (1 + 1e-9); v += step) {
    const int x = margin + static_cast<int>(std::lround(v / max_degrees * (bar_w - 1)));
    fill_rect(bar, x, bar_y + bar_h, 1, 4, kDarkGrey);
    std::string label = fmt(v, 3) + "\u00b0";
    if (v + step > max_degrees * (1 + 1e-9)) label = "\u2265" + label;
    const int tw = text_width(label, font);
    draw_text(bar, std::clamp(x - tw / 2, 0, w - tw), bar_y + bar_h + 6 + font, label, font,
              kDarkGrey);
  }
  return bar;
}

}  // namespace meshdenoise::tools::render
