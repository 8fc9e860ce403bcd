// Comparison sheets in the manner of the paper's Fig. 7: noisy input, every method's result and
// the ground truth side by side from one camera, a zoomed detail below each, and a third row
// coloured by the per-face normal error, each column labelled with the numbers of the run shown.
#include <cmath>
#include <filesystem>
#include <map>

#include "meshdenoise/metrics.h"
#include "meshdenoise_bench/bench.h"
#include "meshdenoise_render/render_gl.h"
#include "meshdenoise_render/render_image.h"
#include "meshdenoise_tools/common.h"

namespace meshdenoise::tools::bench {

namespace fs = std::filesystem;
using namespace render;

namespace {

constexpr int kGap = 6;
constexpr Rgb kBoxColour{170, 20, 30};

std::string file_safe(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '_') c = '_';
  return s;
}

struct Column {
  std::string label, line2;
  const Vertices* V = nullptr;
  bool error_row = true;  // the ground truth gets the colour bar instead
};

// Draws `text` shrunk until it fits `width`.
void fitted_text(Image& img, int x, int y, int width, const std::string& text, int px, bool bold,
                 Rgb colour = kBlack) {
  while (px > 8 && text_width(text, px, bold) > width) --px;
  draw_text(img, x, y, text, px, colour, bold);
}

}  // namespace

bool sheets_available() { return true; }

std::vector<std::pair<int, std::string>> write_sheets(const Results& res, const std::string& dir,
                                                      int panel) {
  std::vector<std::pair<int, std::string>> out;
  const Manifest& man = *res.manifest;
  fs::create_directories(fs::path(dir) / "sheets");
  for (const int ei : res.experiments) {
    const Experiment& e = res.effective[ei];
    if (!e.sheets) continue;
    // Runs kept for sheets, by case, in manifest order of the methods.
    std::vector<int> cases;
    std::map<int, std::map<int, const Run*>> by_case;
    for (const Run& r : res.runs) {
      if (r.experiment != ei || !r.keep_result) continue;
      if (!by_case.count(r.case_index)) cases.push_back(r.case_index);
      by_case[r.case_index][r.method] = &r;
    }
    for (const int ci : cases) {
      const Case& c = res.cases[ci];
      const TriMesh& clean = *c.clean;
      SheetView view;
      view.detail.zoom = 3;
      view.detail.center = std::array<double, 3>{0.5, 0.5, 0.5};
      const auto vit = man.views.find(mesh_base_name(c.mesh));
      if (vit != man.views.end()) view = vit->second;

      std::vector<Column> cols;
      auto numbers = [&](const Vertices& V) {
        const NormalError ne = normal_error(V, clean.V, clean.F);
        const VertexError ve = vertex_error(TriMesh{V, clean.F}, clean);
        return "MSAE " + fmt(ne.msae * 1e3, 3) + "  E_v,2 " + fmt(ve.ev2_bbox * 1e3, 3);
      };
      if (c.truth) cols.push_back({"Noisy input", numbers(c.noisy->V), &c.noisy->V, true});
      else cols.push_back({"Raw scan", "no ground truth", &c.noisy->V, false});
      // A tune experiment shows each method group's best grid point (lowest MSAE).
      std::map<int, const Run*> shown;
      std::vector<std::string> groups;
      std::map<std::string, int> best_of;
      for (const auto& [mi, r] : by_case[ci]) {
        if (!e.tune) {
          shown[mi] = r;
          continue;
        }
        const std::string& g = e.methods[mi].group;
        if (!best_of.count(g)) groups.push_back(g), best_of[g] = mi;
        const Run* b = by_case[ci][best_of[g]];
        if (r->error.empty() && (!b->error.empty() || r->msae < b->msae)) best_of[g] = mi;
      }
      for (const auto& g : groups) shown[best_of[g]] = by_case[ci][best_of[g]];
      for (const auto& [mi, r] : shown) {
        const std::string label = e.tune ? e.methods[mi].group + " tuned" : e.methods[mi].label;
        if (!r->error.empty() || r->V.rows() == 0) {
          cols.push_back({label, "failed", nullptr, false});
          continue;
        }
        if (!c.truth) {
          cols.push_back({label, fmt(r->seconds, 3) + " s", &r->V, false});
          continue;
        }
        cols.push_back({label, "MSAE " + fmt(r->msae * 1e3, 3) + "  E_v,2 " + fmt(r->ev2_bbox * 1e3, 3),
                        &r->V, true});
      }
      if (c.truth) cols.push_back({"Ground truth", "clean mesh", &clean.V, false});

      const FrameBox frame = frame_of(clean.V, clean.F);
      const int title_h = 64, header_h = 46;
      const int W = static_cast<int>(cols.size()) * (panel + kGap) + kGap;
      const int H = title_h + header_h + (c.truth ? 3 : 2) * (panel + kGap) + kGap;
      Image sheet(W, H);
      const std::string where =
          !c.truth ? "raw scan, no ground truth"
          : c.published ? "published noisy mesh"
                      : "Gaussian noise " + fmt(c.level, 3) + " x mean edge length along " +
                            (c.direction == "random" ? "random directions" : "vertex normals") +
                            ", seed " + std::to_string(c.seed);
      fitted_text(sheet, kGap + 4, 26, W - 2 * kGap - 8,
                "experiment " + e.name + " \u2014 " + mesh_base_name(c.mesh) + " (" +
                    std::to_string(clean.V.rows()) + " V, " + std::to_string(clean.F.rows()) +
                    " F), " + where, 20, true);
      fitted_text(sheet, kGap + 4, 52, W - 2 * kGap - 8,
                  c.truth ? "Rows: full view (red box: detail region), zoomed detail, per-face normal "
                            "error. Numbers: MSAE x 1e-3 rad\u00b2 and E_v,2 / bbox diagonal x 1e-3 of the "
                            "run shown."
                          : "Rows: full view (red box: detail region), zoomed detail. No ground truth: "
                            "look, do not score. Numbers: seconds of the run shown.",
                  15, false, kDarkGrey);

      RenderOptions ro;
      ro.width = ro.height = panel;
      const auto box = detail_rectangle(frame, view.full, view.detail, panel, panel);
      for (std::size_t k = 0; k < cols.size(); ++k) {
        const Column& col = cols[k];
        const int x = kGap + static_cast<int>(k) * (panel + kGap);
        const int y0 = title_h;
        fitted_text(sheet, x + 2, y0 + 18, panel - 4, col.label, 17, true);
        fitted_text(sheet, x + 2, y0 + 38, panel - 4, col.line2, 14, false);
        const int y = y0 + header_h;
        if (!col.V) {
          draw_rect(sheet, x, y, panel, panel, kDarkGrey);
          continue;
        }
        RenderOptions plain = ro;
        Image full = render_mesh(*col.V, clean.F, frame, view.full, plain);
        draw_rect(full, box[0], box[1], box[2], box[3], kBoxColour, 2);
        blit(sheet, full, x, y);
        blit(sheet, render_mesh(*col.V, clean.F, frame, view.detail, plain), x, y + panel + kGap);
        draw_rect(sheet, x, y + panel + kGap, panel, panel, {200, 200, 200});
        if (col.error_row) {
          const Eigen::VectorXd theta = face_normal_angles(*col.V, clean.V, clean.F);
          RenderOptions coloured = ro;
          coloured.face_colours.resize(theta.size());
          for (Eigen::Index f = 0; f < theta.size(); ++f)
            coloured.face_colours[f] = error_colour(theta[f] * 180 / M_PI / man.max_error_deg);
          blit(sheet, render_mesh(*col.V, clean.F, frame, view.full, coloured), x,
               y + 2 * (panel + kGap));
        } else if (k + 1 == cols.size()) {
          const int bh = std::max(60, panel / 4);
          blit(sheet, colour_bar(panel, bh, man.max_error_deg), x,
               y + 2 * (panel + kGap) + (panel - bh) / 2);
        }
      }
      std::string name = e.name + "-" + mesh_base_name(c.mesh);
      if (c.published) name += c.truth ? "-published" : "-scan";
      if (!c.published && e.levels.size() > 1) name += "-k" + fmt(c.level, 3);
      if (!c.published && e.directions.size() > 1) name += "-" + c.direction;
      const std::string rel = "sheets/" + file_safe(name) + ".png";
      write_image((fs::path(dir) / rel).string(), sheet);
      out.emplace_back(ei, rel);
    }
  }
  return out;
}

}  // namespace meshdenoise::tools::bench
