// Manifest parsing (format: tools/bench/manifests/README.md) and the mapping of a method line's
// key=value parameters onto the library's options structs.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "meshdenoise/methods.h"
#include "meshdenoise/errors.h"
#include "meshdenoise_bench/bench.h"
#include "meshdenoise_bench/peers.h"
#include "meshdenoise_render/view.h"
#include "meshdenoise_tools/common.h"

namespace meshdenoise::tools::bench {

using render::parse_center;
using render::validate_view;

namespace {

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, sep)) out.push_back(item);
  if (!text.empty() && text.back() == sep) out.emplace_back();
  return out;
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

double to_double(const std::string& s, const std::string& what) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (...) {
    used = 0;
  }
  if (used != s.size() || s.empty() || !std::isfinite(v))
    throw UsageError(what + ": '" + s + "' is not a number");
  return v;
}

int to_int(const std::string& s, const std::string& what) {
  const double v = to_double(s, what);
  if (v != std::floor(v) || std::abs(v) > 1e9) throw UsageError(what + ": '" + s + "' is not an integer");
  return static_cast<int>(v);
}

bool to_bool(const std::string& s, const std::string& what) {
  if (s == "true" || s == "yes" || s == "1") return true;
  if (s == "false" || s == "no" || s == "0") return false;
  throw UsageError(what + ": '" + s + "' is not true/false");
}

Dim to_dim(const std::string& s, const std::string& what) {
  if (s == "mesh") return Dim::Mesh;
  if (s == "level") return Dim::Level;
  if (s == "direction") return Dim::Direction;
  if (s == "method") return Dim::Method;
  throw UsageError(what + ": '" + s + "' is not one of mesh, level, direction, method");
}

// Expands "key=a,b,c" values into the cartesian product, first key varying slowest.
std::vector<MethodSpec> expand(const std::string& label, const std::string& method,
                               const std::string& peer, const Params& params) {
  std::vector<MethodSpec> out(1);
  out[0].label = label;
  out[0].group = label;
  out[0].method = method;
  out[0].peer = peer;
  for (const auto& [key, value] : params) {
    const auto values = split(value, ',');
    std::vector<MethodSpec> next;
    for (const MethodSpec& m : out)
      for (const auto& v : values) {
        MethodSpec n = m;
        n.params.emplace_back(key, v);
        if (values.size() > 1) n.grid += (n.grid.empty() ? "" : " ") + key + "=" + v;
        next.push_back(std::move(n));
      }
    out = std::move(next);
  }
  if (out.size() == 1) return out;
  for (MethodSpec& m : out) m.label = label + " " + m.grid;
  MethodSpec base;
  base.label = base.group = label;
  base.method = method;
  base.peer = peer;
  base.implicit_base = true;
  for (const auto& [key, value] : params)
    if (value.find(',') == std::string::npos) base.params.emplace_back(key, value);
  out.insert(out.begin(), base);
  return out;
}

}  // namespace

std::string mesh_base_name(const std::string& mesh) {
  if (mesh.rfind("shape:", 0) == 0) return split(mesh.substr(6), ':').front();
  std::string name = mesh;
  if (name.rfind("scans/", 0) == 0) return name.substr(6);
  if (name.rfind("pairs/", 0) == 0) {
    name = name.substr(6);
    const auto dash = name.rfind('-');
    if (dash != std::string::npos) name = name.substr(0, dash);
  }
  return name;
}

MethodOptions build_method(const MethodSpec& spec, const std::string& kind,
                           const std::string& context) {
  // Keys are the library's parameter names (meshdenoise/methods.h), plus preset=NAME|kind for a
  // method with presets; kind picks the mesh's kind (cad or smooth).
  try {
    const MethodInfo& m = method_info(spec.method);
    std::string preset;
    if (!m.presets.empty()) preset = m.presets.front().name;
    for (const auto& [key, value] : spec.params) {
      if (key != "preset") continue;
      if (m.presets.empty())
        throw UsageError(context + ": method " + spec.method + " has no presets");
      preset = value == "kind" ? kind : value;
      bool known = false;
      std::string names;
      for (const PresetInfo& p : m.presets) {
        known = known || p.name == preset;
        names += std::string(p.name) + ", ";
      }
      if (!known)
        throw UsageError(context + ": preset '" + value + "' is not " + names.substr(0, names.size() - 2) + " or kind");
    }
    MethodOptions options = method_defaults(spec.method, preset);
    for (const auto& [key, value] : spec.params)
      if (key != "preset") set_parameter_text(options, key, value);
    for (const auto& [key, value] : spec.params)
      if (key != "preset" && !parameter_applies(options, key))
        throw UsageError(context + ": " + key + " applies only with " +
                         std::string(find_parameter(m, key)->applies_when));
    validate(options);
    return options;
  } catch (const InvalidParameterError& e) {
    throw UsageError(context + ": " + e.what());
  }
}

// ------------------------------------------------------------------------------------- parsing

namespace {

struct Line {
  std::string file, text;
  int number = 0;
};

// The manifest's lines with `include FILE` lines (paths relative to the including file)
// replaced by that file's lines.
void load_lines(const std::string& path, int depth, std::vector<Line>& out) {
  if (depth > 8) throw UsageError("manifest '" + path + "': includes nest too deep");
  std::ifstream in(path);
  if (!in) throw UsageError("manifest '" + path + "': cannot open it");
  std::string raw;
  int number = 0;
  while (std::getline(in, raw)) {
    ++number;
    const auto w = words(raw.substr(0, raw.find('#')));
    if (!w.empty() && w[0] == "include") {
      if (w.size() != 2)
        throw UsageError("manifest '" + path + "' line " + std::to_string(number) +
                         ": expected 'include FILE'");
      load_lines((std::filesystem::path(path).parent_path() / w[1]).string(), depth + 1, out);
      continue;
    }
    out.push_back({path, raw, number});
  }
}

}  // namespace

Manifest read_manifest(const std::string& path) {
  std::vector<Line> lines;
  load_lines(path, 0, lines);
  Manifest manifest;
  manifest.path = path;

  std::map<std::string, std::vector<MethodSpec>> global_methods;
  std::vector<std::string> global_order;
  Experiment* e = nullptr;
  std::set<std::string> names;
  for (const Line& source : lines) {
    const std::string where = "manifest '" + source.file + "' line " + std::to_string(source.number);
    const std::filesystem::path dir = std::filesystem::path(source.file).parent_path();
    const std::string line = source.text.substr(0, source.text.find('#'));
    const auto w = words(line);
    if (w.empty()) continue;
    const std::string& d = w[0];
    auto rest = [&] {
      const auto p = line.find(d) + d.size();
      std::string r = line.substr(p);
      r.erase(0, r.find_first_not_of(" \t"));
      r.erase(r.find_last_not_of(" \t\r") + 1);
      return r;
    };
    auto need = [&](std::size_t n, const char* usage) {
      if (w.size() < n) throw UsageError(where + ": expected '" + usage + "'");
    };
    auto parse_method = [&](std::size_t first) {
      need(first + 2, "method LABEL METHOD [key=value[,value...] ...]");
      Params params;
      for (std::size_t i = first + 2; i < w.size(); ++i) {
        const auto eq = w[i].find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == w[i].size())
          throw UsageError(where + ": parameter '" + w[i] + "' is not key=value");
        params.emplace_back(w[i].substr(0, eq), w[i].substr(eq + 1));
      }
      // METHOD is a library method, or peer=NAME with the peer's own parameters.
      const std::string& method = w[first + 1];
      const std::string peer = method.rfind("peer=", 0) == 0 ? method.substr(5) : "";
      if (peer.empty() && method == "peer") throw UsageError(where + ": expected peer=NAME");
      if (!peer.empty()) {
        try {
          peer_info(peer);
        } catch (const UsageError& err) {
          throw UsageError(where + ": " + err.what());
        }
      }
      auto specs = expand(w[first], peer.empty() ? method : peer, peer, params);
      for (const auto& s : specs) {  // validates keys and ranges
        if (peer.empty()) build_method(s, "cad", where);
        else peer_parameters(peer_info(peer), s.params, where);
      }
      return specs;
    };

    if (d == "experiment") {
      need(2, "experiment NAME");
      if (!names.insert(w[1]).second) throw UsageError(where + ": experiment '" + w[1] + "' repeats");
      manifest.experiments.emplace_back();
      e = &manifest.experiments.back();
      e->name = w[1];
      e->title = w[1];
      continue;
    }
    if (!e) {  // global directives
      if (d == "title") manifest.title = rest();
      else if (d == "cad" || d == "smooth") {
        for (std::size_t i = 1; i < w.size(); ++i) manifest.kind[w[i]] = d;
      } else if (d == "max-error") {
        need(2, "max-error DEGREES");
        manifest.max_error_deg = to_double(w[1], where + ": max-error");
      } else if (d == "expected") {
        need(2, "expected FILE");
        manifest.expected = (dir / w[1]).string();
      } else if (d == "view") {
        need(2, "view MESH [az=A] [el=E] [up=AXIS] [detail=X,Y,Z] [zoom=F]");
        SheetView v;
        v.detail.zoom = 3;
        v.detail.center = std::array<double, 3>{0.5, 0.5, 0.5};
        for (std::size_t i = 2; i < w.size(); ++i) {
          const auto eq = w[i].find('=');
          const std::string key = w[i].substr(0, eq), value = eq == std::string::npos ? "" : w[i].substr(eq + 1);
          const std::string what = where + ": " + key;
          if (key == "az") v.full.azimuth = to_double(value, what);
          else if (key == "el") v.full.elevation = to_double(value, what);
          else if (key == "up") v.full.up = value;
          else if (key == "zoom") v.detail.zoom = to_double(value, what);
          else if (key == "detail") v.detail.center = parse_center(value, what);
          else throw UsageError(where + ": view key '" + key + "' is not az, el, up, detail or zoom");
        }
        v.detail.azimuth = v.full.azimuth;
        v.detail.elevation = v.full.elevation;
        v.detail.up = v.full.up;
        validate_view(v.full, where);
        validate_view(v.detail, where);
        manifest.views[w[1]] = v;
      } else if (d == "method") {
        if (global_methods.count(w.size() > 1 ? w[1] : ""))
          throw UsageError(where + ": method label '" + w[1] + "' repeats");
        global_methods[w.size() > 1 ? w[1] : ""] = parse_method(1);
        global_order.push_back(w[1]);
      } else {
        throw UsageError(where + ": unknown directive '" + d +
                         "' before the first experiment (title, include, cad, smooth, view, "
                         "max-error, expected, method, experiment)");
      }
      continue;
    }
    // experiment directives
    if (d == "title") e->title = rest();
    else if (d == "note") e->note += (e->note.empty() ? "" : " ") + rest();
    else if (d == "kind") {
      need(2, "kind table|tune");
      if (w[1] != "table" && w[1] != "tune") throw UsageError(where + ": kind is table or tune");
      e->tune = w[1] == "tune";
    } else if (d == "meshes") {
      need(2, "meshes NAME...");
      e->meshes.assign(w.begin() + 1, w.end());
    } else if (d == "levels") {
      need(2, "levels K...");
      e->levels.clear();
      for (std::size_t i = 1; i < w.size(); ++i) e->levels.push_back(to_double(w[i], where + ": levels"));
    } else if (d == "directions") {
      need(2, "directions normal|random...");
      e->directions.assign(w.begin() + 1, w.end());
      for (const auto& x : e->directions)
        if (x != "normal" && x != "random") throw UsageError(where + ": direction '" + x + "' is not normal or random");
    } else if (d == "seeds") {
      need(2, "seeds S...");
      e->seeds.clear();
      for (std::size_t i = 1; i < w.size(); ++i) {
        const int s = to_int(w[i], where + ": seeds");
        if (s < 0) throw UsageError(where + ": seeds must be >= 0");
        e->seeds.push_back(static_cast<std::uint64_t>(s));
      }
    } else if (d == "fraction") {
      need(2, "fraction F");
      e->fraction = to_double(w[1], where + ": fraction");
      if (!(e->fraction > 0 && e->fraction <= 1)) throw UsageError(where + ": fraction must be in (0, 1]");
    } else if (d == "methods") {
      for (std::size_t i = 1; i < w.size(); ++i) {
        const auto it = global_methods.find(w[i]);
        if (it == global_methods.end()) throw UsageError(where + ": no global method labelled '" + w[i] + "'");
        e->methods.insert(e->methods.end(), it->second.begin(), it->second.end());
      }
    } else if (d == "method") {
      const auto specs = parse_method(1);
      e->methods.insert(e->methods.end(), specs.begin(), specs.end());
    } else if (d == "rows" || d == "columns") {
      auto& dims = d == "rows" ? e->rows : e->columns;
      dims.clear();
      for (std::size_t i = 1; i < w.size(); ++i) dims.push_back(to_dim(w[i], where + ": " + d));
    } else if (d == "sheets") {
      need(2, "sheets yes|no");
      e->sheets = to_bool(w[1], where + ": sheets");
    } else if (d == "paper") {
      need(6, "paper ROW COLUMN MSAE EV2 SECONDS");
      e->paper[{w[1], w[2]}] = {to_double(w[3], where), to_double(w[4], where), to_double(w[5], where)};
    } else if (d == "quick") {
      need(3, "quick meshes|levels|seeds VALUE...");
      e->has_quick = true;
      if (w[1] == "meshes") e->quick_meshes = std::vector<std::string>(w.begin() + 2, w.end());
      else if (w[1] == "levels") {
        e->quick_levels.emplace();
        for (std::size_t i = 2; i < w.size(); ++i) e->quick_levels->push_back(to_double(w[i], where));
      } else if (w[1] == "seeds") {
        e->quick_seeds.emplace();
        for (std::size_t i = 2; i < w.size(); ++i)
          e->quick_seeds->push_back(static_cast<std::uint64_t>(std::max(0, to_int(w[i], where))));
      } else throw UsageError(where + ": quick takes meshes, levels or seeds");
    } else {
      throw UsageError(where + ": unknown directive '" + d +
                       "' in an experiment (title, note, kind, meshes, levels, directions, seeds, "
                       "fraction, methods, method, rows, columns, sheets, paper, quick)");
    }
  }
  if (manifest.experiments.empty()) throw UsageError("manifest '" + path + "': no experiment");
  for (auto& x : manifest.experiments) {
    const std::string where = "manifest '" + path + "' experiment " + x.name;
    if (!x.tune)
      std::erase_if(x.methods, [](const MethodSpec& m) { return m.implicit_base; });
    if (x.meshes.empty()) throw UsageError(where + ": no meshes");
    if (x.methods.empty()) throw UsageError(where + ": no methods");
    std::set<std::string> labels;
    for (const auto& m : x.methods)
      if (!labels.insert(m.label).second) throw UsageError(where + ": method label '" + m.label + "' repeats");
    std::set<Dim> used(x.rows.begin(), x.rows.end());
    for (Dim dim : x.columns)
      if (!used.insert(dim).second) throw UsageError(where + ": a dimension is both a row and a column");
  }
  return manifest;
}

}  // namespace meshdenoise::tools::bench
