// Benchmark reports: results.csv, summary.csv, results.json and the Markdown report.
#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "meshdenoise/errors.h"
#include "meshdenoise_bench/bench.h"
#include "meshdenoise_bench/peers.h"
#include "meshdenoise_tools/common.h"
#include "meshdenoise_tools/json.h"

namespace meshdenoise::tools::bench {

namespace fs = std::filesystem;

namespace {

std::string csv(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string num(double v, int digits = 3) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// 3 significant digits without exponent for the table cells (values ~0.1 .. 1000).
std::string sig(double v) {
  if (!std::isfinite(v)) return "-";
  const double a = std::abs(v);
  const int digits = a >= 100 ? 0 : a >= 10 ? 1 : a >= 1 ? 2 : 3;
  return num(v, digits);
}

std::string thousands(int n) {
  return n >= 1000 ? fmt(n / 1000.0, 3) + "K" : std::to_string(n);
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : sep) + x;
  return out;
}

std::string seeds_text(const std::vector<std::uint64_t>& s) {
  std::vector<std::string> v;
  for (auto x : s) v.push_back(std::to_string(x));
  return join(v, ", ");
}

std::string today() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", std::gmtime(&t));
  return buf;
}

// "Intel(R) Xeon(R) ... (2 cores)" from /proc/cpuinfo, or the core count alone.
std::string machine_text() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  const std::string cores = std::to_string(std::thread::hardware_concurrency()) + " cores";
  return model.empty() ? cores : model + ", " + cores;
}

std::string mesh_label(const Aggregate& a) {
  std::string name = a.mesh.rfind("pairs/", 0) == 0 ? a.mesh.substr(6) + " (published noisy)"
                                                    : a.mesh;
  return name + " (" + thousands(a.vertices) + ", " + thousands(a.faces) + ")";
}

std::string dim_text(Dim d, const Experiment& e, const Aggregate& a, bool header) {
  switch (d) {
    case Dim::Mesh: return header ? mesh_label(a) : a.mesh;
    case Dim::Level: return a.published ? "published" : (header ? "k = " : "") + fmt(a.level, 3);
    case Dim::Direction: return a.published ? "published" : a.direction;
    case Dim::Method: return e.methods[a.method].label;
  }
  return "";
}

std::string key_of(const std::vector<Dim>& dims, const Experiment& e, const Aggregate& a,
                   bool header) {
  std::vector<std::string> parts;
  for (Dim d : dims) parts.push_back(dim_text(d, e, a, header));
  return join(parts, header ? ", " : " ");
}

const char* dim_name(Dim d) {
  switch (d) {
    case Dim::Mesh: return "mesh (V, F)";
    case Dim::Level: return "noise level";
    case Dim::Direction: return "direction";
    case Dim::Method: return "method";
  }
  return "";
}

std::string noise_text(const Experiment& e, bool any_synthetic, bool any_published) {
  std::string s;
  if (any_synthetic) {
    std::vector<std::string> lv;
    for (double l : e.levels) lv.push_back(fmt(l, 3));
    std::vector<std::string> dirs;
    for (const auto& d : e.directions)
      dirs.push_back(d == "normal" ? "along the vertex normals" : "along uniformly random directions");
    s = "Gaussian noise of standard deviation " + join(lv, ", ") +
        " x mean edge length, " + join(dirs, " / ") + ", " +
        (e.fraction < 1 ? "on " + fmt(e.fraction * 100, 3) + "% of the vertices chosen at random (impulsive)"
                        : std::string("on every vertex")) +
        " (add_noise), seeds " + seeds_text(e.seeds) + ".";
  }
  if (any_published)
    s += std::string(s.empty() ? "" : " ") +
         "Published noisy meshes (shared data pairs/): the noise is as published, one run each.";
  return s;
}

// ------------------------------------------------------------------------------------ Markdown

std::string cell(const Aggregate& a) {
  if (a.msae.n == 0) return "failed: " + (a.errors.empty() ? std::string("?") : a.errors.front());
  std::string s = sig(a.msae.mean * 1e3);
  if (a.msae.n > 1) s += " ±" + sig(a.msae.sd * 1e3);
  s += ", " + sig(a.ev2_bbox.mean * 1e3);
  if (a.ev2_bbox.n > 1) s += " ±" + sig(a.ev2_bbox.sd * 1e3);
  s += "; " + sig(a.seconds.mean) + " s";
  if (!a.errors.empty()) s += " (" + std::to_string(a.errors.size()) + " failed)";
  return s;
}

std::string units_text(const Results& res, const Experiment& e, bool spread) {
  const auto& st = res.settings;
  std::string s =
      "Cells: MSAE (x 1e-3 rad^2, mean squared angle between result and ground-truth face "
      "normals), E_v,2 divided by the ground truth's bounding-box diagonal (x 1e-3); seconds";
  s += spread ? ". Each value is the mean ± sample standard deviation over the seeds, seconds the "
                "mean. "
              : ". ";
  s += "Seconds: wall time of one in-process denoise() call (normal filtering and vertex update, "
       "without I/O and metrics), " + std::to_string(st.threads) + " OpenMP thread" +
       (st.threads == 1 ? "" : "s") + " per run, " + std::to_string(st.jobs) + " run" +
       (st.jobs == 1 ? "" : "s") + " at a time on a " +
       std::to_string(std::thread::hardware_concurrency()) + "-core machine.";
  if (!e.paper.empty())
    s += " Below each cell in italics: the paper's Table 1 (docs/methods/paper-table1.md; MSAE x 1e-3 "
         "rad^2, E_v,2 x 1e-3; seconds on a 2.6 GHz i7 laptop, 2019).";
  s += " Bold: lowest MSAE of the row.";
  return s;
}

void table_markdown(std::ostream& md, const Experiment& e, int ei,
                    const std::vector<Aggregate>& aggs) {
  std::vector<const Aggregate*> mine;
  for (const auto& a : aggs)
    if (a.experiment == ei) mine.push_back(&a);
  std::vector<std::string> rows, cols, row_headers, col_headers;
  std::map<std::pair<std::string, std::string>, const Aggregate*> cells;
  for (const Aggregate* a : mine) {
    const std::string r = key_of(e.rows, e, *a, false), c = key_of(e.columns, e, *a, false);
    if (std::find(rows.begin(), rows.end(), r) == rows.end()) {
      rows.push_back(r);
      row_headers.push_back(key_of(e.rows, e, *a, true));
    }
    if (std::find(cols.begin(), cols.end(), c) == cols.end()) {
      cols.push_back(c);
      col_headers.push_back(key_of(e.columns, e, *a, true));
    }
    cells[{r, c}] = a;
  }
  std::vector<std::string> corner;
  for (Dim d : e.rows) corner.push_back(dim_name(d));
  md << "| " << (corner.empty() ? std::string("") : join(corner, ", ")) << " |";
  for (const auto& h : col_headers) md << " " << (h.empty() ? "result" : h) << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < cols.size(); ++i) md << "---|";
  md << "\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    double best = INFINITY;
    const bool bold = std::find(e.columns.begin(), e.columns.end(), Dim::Method) != e.columns.end();
    for (const auto& c : cols) {
      const auto it = cells.find({rows[i], c});
      if (it != cells.end() && it->second->msae.n > 0) best = std::min(best, it->second->msae.mean);
    }
    md << "| " << (row_headers[i].empty() ? "all" : row_headers[i]) << " |";
    for (const auto& c : cols) {
      const auto it = cells.find({rows[i], c});
      md << " ";
      if (it == cells.end()) {
        md << "-";
      } else {
        const std::string text = cell(*it->second);
        const bool is_best = bold && cols.size() > 1 && it->second->msae.n > 0 &&
                             it->second->msae.mean == best;
        md << (is_best ? "**" + text + "**" : text);
        const auto p = e.paper.find({rows[i], c});
        if (p != e.paper.end())
          md << "<br>*paper " << sig(p->second.msae) << ", " << sig(p->second.ev2) << "; "
             << sig(p->second.seconds) << " s*";
      }
      md << " |";
    }
    md << "\n";
  }
}

void details_markdown(std::ostream& md, const Experiment& e, int ei,
                      const std::vector<Aggregate>& aggs) {
  md << "<details><summary>All numbers of this experiment</summary>\n\n"
     << "| mesh | level | direction | method | seeds | MSAE x 1e-3 rad^2 | mean angle (deg) | "
        "flipped faces | E_v,2/bbox x 1e-3 | E_v,2 (mesh units) | seconds | CPU seconds |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto pm = [](const Stat& s, double scale, int digits) {
    if (s.n == 0) return std::string("-");
    std::string t = num(s.mean * scale, digits);
    if (s.n > 1) t += " ± " + num(s.sd * scale, digits);
    return t;
  };
  for (const auto& a : aggs) {
    if (a.experiment != ei) continue;
    md << "| " << a.mesh << " | " << (a.published ? "published" : fmt(a.level, 3)) << " | "
       << a.direction << " | " << e.methods[a.method].label << " | "
       << (a.published ? "-" : seeds_text(a.seeds)) << " | " << pm(a.msae, 1e3, 3) << " | "
       << pm(a.mean_angle, 1, 2) << " | " << pm(a.flipped, 1, 1) << " | " << pm(a.ev2_bbox, 1e3, 3)
       << " | " << pm(a.ev2, 1, 5) << " | " << pm(a.seconds, 1, 2) << " | "
       << pm(a.cpu_seconds, 1, 2) << " |";
    if (!a.errors.empty()) md << " failed: " << a.errors.front();
    md << "\n";
  }
  md << "\n</details>\n\n";
}

// A group's base run (its defaults), its best run (lowest mean MSAE; a grid point wins a tie with
// the base, so that a base equal to a grid point is reported as that point) and its run count.
struct Best {
  const Aggregate *base = nullptr, *best = nullptr;
  int points = 0;
};
Best base_and_best(const Experiment& e, const std::vector<const Aggregate*>& runs, const std::string& g) {
  Best b;
  for (const Aggregate* a : runs) {
    const MethodSpec& m = e.methods[a->method];
    if (m.group != g) continue;
    ++b.points;
    if (m.grid.empty()) b.base = a;
    if (a->msae.n == 0) continue;
    if (!b.best || a->msae.mean < b.best->msae.mean ||
        (a->msae.mean == b.best->msae.mean && !m.grid.empty()))
      b.best = a;
  }
  return b;
}

// The grid keys whose value in `m` is the smallest or largest of its group's grid: a best point
// there may not be the optimum. A peer's value at the end of the peer's own range is not an edge
// (the grid cannot go further).
std::vector<std::string> grid_edges(const Experiment& e, const MethodSpec& m) {
  std::vector<std::string> out;
  if (m.grid.empty()) return out;
  for (const auto& [key, value] : m.params) {
    double lo = INFINITY, hi = -INFINITY;
    std::set<std::string> values;
    for (const MethodSpec& o : e.methods) {
      if (o.group != m.group || o.grid.empty()) continue;
      for (const auto& [k, v] : o.params)
        if (k == key) {
          values.insert(v);
          char* end = nullptr;
          const double x = std::strtod(v.c_str(), &end);
          if (end && *end == '\0') lo = std::min(lo, x), hi = std::max(hi, x);
        }
    }
    if (values.size() < 2) continue;
    char* end = nullptr;
    const double x = std::strtod(value.c_str(), &end);
    if (!m.peer.empty())
      for (const PeerParameter& q : peer_info(m.peer).parameters)
        if (key == q.name && (x == q.min || x == q.max)) lo = -INFINITY, hi = INFINITY;
    if (end && *end == '\0' && (x == lo || x == hi)) out.push_back(key + "=" + value);
  }
  return out;
}

void tune_markdown(std::ostream& md, const Experiment& e, int ei,
                   const std::vector<Aggregate>& aggs) {
  md << "| mesh (V, F) | method | defaults: MSAE x 1e-3, mean angle, E_v,2/bbox x 1e-3; s | "
        "tuned: MSAE x 1e-3, mean angle, E_v,2/bbox x 1e-3; s | best parameters | grid points | "
        "ASO CPU s / CPU s (defaults, tuned) |\n"
     << "|---|---|---|---|---|---|---|\n";
  // Group by case (mesh, level, direction) and method group, in manifest order.
  std::vector<std::string> groups;
  for (const auto& m : e.methods)
    if (std::find(groups.begin(), groups.end(), m.group) == groups.end()) groups.push_back(m.group);
  std::vector<std::string> cases;
  std::map<std::string, std::vector<const Aggregate*>> by_case;
  for (const auto& a : aggs) {
    if (a.experiment != ei) continue;
    const std::string k = a.mesh + "|" + fmt(a.level, 6) + "|" + a.direction;
    if (!by_case.count(k)) cases.push_back(k);
    by_case[k].push_back(&a);
  }
  for (const auto& k : cases) {
    // ASO's defaults and tuned runs of this case: the time ratio's numerator.
    const Aggregate *aso_base = nullptr, *aso_best = nullptr;
    for (const auto& g : groups) {
      const auto [base, best, points] = base_and_best(e, by_case[k], g);
      (void)points;
      if (base && e.methods[base->method].method == "aso" && e.methods[base->method].peer.empty()) {
        aso_base = base;
        aso_best = best;
        break;
      }
    }
    for (const auto& g : groups) {
      const auto [base, best, points] = base_and_best(e, by_case[k], g);
      if (points == 0) continue;
      const Aggregate* any = base ? base : best;
      if (!any) continue;
      auto numbers = [](const Aggregate* a) {
        if (!a || a->msae.n == 0) return std::string("failed");
        return sig(a->msae.mean * 1e3) + ", " + sig(a->mean_angle.mean) + "°, " +
               sig(a->ev2_bbox.mean * 1e3) + "; " + sig(a->seconds.mean) + " s";
      };
      std::string params = best ? e.methods[best->method].grid : "";
      if (best && params.empty()) params = "(defaults)";
      if (best) {
        const auto edges = grid_edges(e, e.methods[best->method]);
        if (!edges.empty()) params += " (on the grid's edge: " + join(edges, ", ") + ")";
      }
      auto ratio = [](const Aggregate* num, const Aggregate* den) {
        if (!num || !den || num->cpu_seconds.n == 0 || den->cpu_seconds.n == 0 ||
            den->cpu_seconds.mean <= 0)
          return std::string("-");
        return sig(num->cpu_seconds.mean / den->cpu_seconds.mean);
      };
      md << "| " << mesh_label(*any) << (any->published ? "" : ", k = " + fmt(any->level, 3) + " " + any->direction)
         << " | " << g << " | " << numbers(base) << " | " << (best ? "**" + numbers(best) + "**" : "-")
         << " | " << params << " | " << points << " | " << ratio(aso_base, base) << ", "
         << ratio(aso_best, best) << " |\n";
    }
  }
}

// The peers of the selected experiments: what runs, from which package, defaults and timing.
void peers_markdown(std::ostream& md, const Results& res) {
  std::vector<std::string> used;
  for (const int ei : res.experiments)
    for (const auto& m : res.effective[ei].methods)
      if (!m.peer.empty() && std::find(used.begin(), used.end(), m.peer) == used.end())
        used.push_back(m.peer);
  if (used.empty()) return;
  md << "## Peers\n\n"
     << "Other projects' filters on the same noisy inputs (tools/bench/include/meshdenoise_bench/"
        "peers.h). Every peer must return the input's vertex count and face list unchanged "
        "(checked on every run), so the metrics compare vertex i with vertex i. Seconds cover the "
        "filter call only: CGAL in-process, steady_clock around the CGAL calls (one thread); "
        "Open3D and VTK in a long-lived Python driver (imports once), time.perf_counter around "
        "the filter call; MeshLab: wall time of `xvfb-run meshlabserver` with the filter minus "
        "the fastest of three runs loading and saving the same mesh without it (meshlabserver "
        "reports no per-filter time, so these are the least precise, about ±0.05 s). CPU seconds "
        "(results.csv, the time ratios): the same spans in CPU time (MeshLab: its process tree's "
        "rusage minus the baseline's), which waits less on a loaded machine than wall time.\n\n"
     << "| peer | call | Debian package | defaults | where the defaults come from |\n"
     << "|---|---|---|---|---|\n";
  for (const auto& name : used) {
    const PeerInfo& p = peer_info(name);
    std::vector<std::string> d;
    for (const auto& q : p.parameters)
      d.push_back(std::string(q.name) + "=" + fmt(q.value, 6) + " (" + q.native + ")");
    md << "| " << p.name << " | " << p.call << " | " << p.package << " | " << join(d, ", ")
       << " | " << p.defaults << " |\n";
  }
  md << "\n";
}

}  // namespace

void write_reports(const Results& res, const std::vector<Aggregate>& aggs, const std::string& dir,
                   const std::string& command, const std::vector<std::pair<int, std::string>>& sheets) {
  fs::create_directories(dir);
  const Manifest& man = *res.manifest;

  // results.csv: one line per run.
  {
    std::ofstream out(fs::path(dir) / "results.csv");
    out << "experiment,mesh,vertices,faces,level,direction,seed,label,method,msae_rad2,"
           "mean_angle_deg,flipped,ev2,ev2_bbox,seconds,seconds_normals,seconds_vertices,"
           "cpu_seconds,iterations,threads,jobs,parameters,error\n";
    for (const Run& r : res.runs) {
      const Case& c = res.cases[r.case_index];
      const Experiment& e = res.effective[r.experiment];
      const MethodSpec& m = e.methods[r.method];
      out << csv(e.name) << "," << csv(c.mesh) << "," << c.clean->V.rows() << "," << c.clean->F.rows()
          << "," << (c.published ? "published" : json_number(c.level)) << "," << c.direction << ","
          << c.seed << "," << csv(m.label) << "," << m.method << "," << json_number(r.msae) << ","
          << json_number(r.mean_angle_deg) << "," << r.flipped << "," << json_number(r.ev2) << ","
          << json_number(r.ev2_bbox) << "," << json_number(r.seconds) << ","
          << json_number(r.seconds_normals) << "," << json_number(r.seconds_vertices) << ","
          << json_number(r.cpu_seconds) << "," << r.iterations << "," << res.settings.threads << "," << res.settings.jobs << ","
          << csv(r.parameters_json) << "," << csv(r.error) << "\n";
    }
    if (!out) throw IoError("cannot write '" + (fs::path(dir) / "results.csv").string() + "'");
  }
  // summary.csv: one line per aggregate.
  {
    std::ofstream out(fs::path(dir) / "summary.csv");
    out << "experiment,mesh,vertices,faces,level,direction,label,seeds,msae_mean,msae_sd,"
           "mean_angle_deg_mean,flipped_mean,ev2_bbox_mean,ev2_bbox_sd,ev2_mean,seconds_mean,"
           "seconds_sd,failed\n";
    for (const auto& a : aggs) {
      const Experiment& e = res.effective[a.experiment];
      out << csv(e.name) << "," << csv(a.mesh) << "," << a.vertices << "," << a.faces << ","
          << (a.published ? "published" : json_number(a.level)) << "," << a.direction << ","
          << csv(e.methods[a.method].label) << "," << a.msae.n << "," << json_number(a.msae.mean)
          << "," << json_number(a.msae.sd) << "," << json_number(a.mean_angle.mean) << ","
          << json_number(a.flipped.mean) << "," << json_number(a.ev2_bbox.mean) << ","
          << json_number(a.ev2_bbox.sd) << "," << json_number(a.ev2.mean) << ","
          << json_number(a.seconds.mean) << "," << json_number(a.seconds.sd) << ","
          << a.errors.size() << "\n";
    }
  }
  // results.json: settings, every run, every aggregate.
  {
    std::ofstream out(fs::path(dir) / "results.json");
    JsonObject head;
    head.add("manifest", man.path).add("command", command).add("data", res.settings.data_dir)
        .add("jobs", res.settings.jobs).add("threads_per_run", res.settings.threads)
        .add("quick", res.settings.quick).add("wall_seconds", res.wall_seconds)
        .add("version", version())
        .add("units", "msae rad^2; mean_angle degrees; ev2 mesh units; ev2_bbox = ev2 / "
                      "bounding-box diagonal of the ground truth; seconds = wall time of one "
                      "denoise() call without I/O");
    std::string h = head.str();
    h.pop_back();
    out << h << ",\n\"runs\": [\n";
    for (std::size_t i = 0; i < res.runs.size(); ++i) {
      const Run& r = res.runs[i];
      const Case& c = res.cases[r.case_index];
      const Experiment& e = res.effective[r.experiment];
      JsonObject j;
      j.add("experiment", e.name).add("mesh", c.mesh).add("vertices", static_cast<int>(c.clean->V.rows()))
          .add("faces", static_cast<int>(c.clean->F.rows()));
      if (c.published) j.add_null("level"); else j.add("level", c.level);
      j.add("direction", c.direction).add("seed", c.seed).add("label", e.methods[r.method].label)
          .add("method", e.methods[r.method].method);
      if (r.error.empty()) {
        j.add("msae", r.msae).add("mean_angle_deg", r.mean_angle_deg).add("flipped", r.flipped)
            .add("ev2", r.ev2).add("ev2_bbox", r.ev2_bbox).add("seconds", r.seconds)
            .add("seconds_normals", r.seconds_normals).add("seconds_vertices", r.seconds_vertices)
            .add("cpu_seconds", r.cpu_seconds).add("iterations", r.iterations);
        std::string s = j.str();
        s.pop_back();
        out << s << ", \"parameters\": " << (r.parameters_json.empty() ? "null" : r.parameters_json) << "}";
      } else {
        j.add("error", r.error);
        out << j.str();
      }
      out << (i + 1 < res.runs.size() ? ",\n" : "\n");
    }
    out << "],\n\"aggregates\": [\n";
    for (std::size_t i = 0; i < aggs.size(); ++i) {
      const Aggregate& a = aggs[i];
      const Experiment& e = res.effective[a.experiment];
      JsonObject j;
      j.add("experiment", e.name).add("mesh", a.mesh);
      if (a.published) j.add_null("level"); else j.add("level", a.level);
      j.add("direction", a.direction).add("label", e.methods[a.method].label).add("runs", a.msae.n)
          .add("failed", static_cast<int>(a.errors.size()))
          .add("msae_mean", a.msae.mean).add("msae_sd", a.msae.sd)
          .add("ev2_bbox_mean", a.ev2_bbox.mean).add("ev2_bbox_sd", a.ev2_bbox.sd)
          .add("mean_angle_deg_mean", a.mean_angle.mean).add("flipped_mean", a.flipped.mean)
          .add("seconds_mean", a.seconds.mean).add("seconds_sd", a.seconds.sd);
      out << j.str() << (i + 1 < aggs.size() ? ",\n" : "\n");
    }
    out << "]}\n";
  }

  // README.md: the report.
  std::ofstream md(fs::path(dir) / "README.md");
  md << "# " << (man.title.empty() ? "meshdenoise benchmark" : man.title) << "\n\n"
     << "Generated by meshdenoise " << version() << " on " << today() << " with\n\n"
     << "```\n" << command << "\n```\n\n"
     << "Manifest `" << man.path << "`; data folder `" << res.settings.data_dir << "`; machine: "
     << machine_text() << ". " << res.runs.size() << " runs in " << sig(res.wall_seconds) << " s of wall time ("
     << res.settings.jobs << " at a time, " << res.settings.threads << " OpenMP thread"
     << (res.settings.threads == 1 ? "" : "s") << " each). Every number below is in "
     << "`results.csv` (one line per run), `summary.csv` (per seed group) and `results.json`.\n\n"
     << "Metrics (docs/methods/metrics.md): MSAE = mean over faces of the squared angle between "
        "result and ground-truth face normals, in rad^2; E_v,2 = area-weighted RMS distance of "
        "the result's vertices to the ground-truth surface (Zheng et al. 2011), reported divided by "
        "the ground truth's bounding-box diagonal. Both x 1e-3 as in the paper's Table 1.\n\n";
  for (const SkippedPeer& sp : res.skipped)
    md << "**Skipped: peer " << sp.peer << "** (" << sp.runs << " runs): " << sp.reason
       << ". `scripts/install-deps.sh --with-peers` installs the peers' Debian packages.\n\n";
  peers_markdown(md, res);
  for (const int ei : res.experiments) {
    const Experiment& e = res.effective[ei];
    bool syn = false, pub = false;
    for (const auto& a : aggs)
      if (a.experiment == ei) (a.published ? pub : syn) = true;
    md << "## " << e.title << "\n\n";
    if (!e.note.empty()) md << e.note << "\n\n";
    md << noise_text(e, syn, pub) << "\n\n";
    // One entry per manifest line: grid values joined again ("k=10,20,40").
    std::vector<std::string> ms, seen;
    for (const auto& m : e.methods) {
      if (std::find(seen.begin(), seen.end(), m.group) != seen.end()) continue;
      seen.push_back(m.group);
      std::vector<std::pair<std::string, std::vector<std::string>>> values;
      for (const auto& o : e.methods) {
        if (o.group != m.group || o.implicit_base) continue;  // grid points hold every key, in order
        for (const auto& [k, v] : o.params) {
          auto it = std::find_if(values.begin(), values.end(), [&](const auto& x) { return x.first == k; });
          if (it == values.end()) values.push_back({k, {v}});
          else if (std::find(it->second.begin(), it->second.end(), v) == it->second.end())
            it->second.push_back(v);
        }
      }
      std::vector<std::string> p;
      for (const auto& [k, v] : values) p.push_back(k + "=" + join(v, ","));
      ms.push_back(m.group + " = `" + (m.peer.empty() ? m.method : "peer=" + m.peer) +
                   (p.empty() ? "" : " " + join(p, " ")) + "`");
    }
    md << "Methods: " << join(ms, "; ") << ". Parameters not named are the defaults: the "
       << "library's (aso preset=kind: cad for CAD meshes, smooth for organic ones) or the peer's "
          "own (see Peers); every run's full parameter set is in results.json.\n\n";
    if (e.tune) {
      md << "Tuning: every grid point of each method was run against the ground truth; 'best' is "
            "the point with the lowest mean MSAE over seeds " << seeds_text(e.seeds)
         << ", 'preset' the method with the library's defaults. MSAE x 1e-3 rad^2, E_v,2 / "
            "bounding-box diagonal x 1e-3, means over seeds; seconds: one denoise() call, "
         << res.settings.threads << " thread(s), " << res.settings.jobs << " run(s) at a time.\n\n";
      tune_markdown(md, e, ei, aggs);
      md << "\n";
    } else {
      md << units_text(res, e, e.seeds.size() > 1 && syn) << "\n\n";
      table_markdown(md, e, ei, aggs);
      md << "\n";
    }
    for (const auto& [sei, path] : sheets)
      if (sei == ei) md << "![" << path << "](" << path << ")\n\n";
    details_markdown(md, e, ei, aggs);
  }
  if (!md) throw IoError("cannot write '" + (fs::path(dir) / "README.md").string() + "'");
}

}  // namespace meshdenoise::tools::bench
