#include "cli_parameters.h"

#include <algorithm>
#include <vector>

#include "meshdenoise/errors.h"

namespace meshdenoise::cli {
namespace {

// A parameter name and the methods that have it (with their own description).
struct Shared {
  std::string name;
  std::vector<std::pair<const MethodInfo*, const ParameterInfo*>> uses;
};

std::vector<Shared> shared_parameters() {
  std::vector<Shared> out;
  for (const MethodInfo& m : methods())
    for (const ParameterInfo& p : m.parameters) {
      auto it = std::find_if(out.begin(), out.end(), [&](const Shared& s) { return s.name == p.name; });
      if (it == out.end()) it = out.insert(out.end(), Shared{std::string(p.name), {}});
      it->uses.emplace_back(&m, &p);
    }
  return out;
}

std::string join(const std::vector<std::string>& items, const char* sep = ", ") {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

// "aso cad 4, aso smooth 8, tv 4": the default of every method (and preset) that has it.
std::string defaults_text(const Shared& s) {
  std::vector<std::string> parts;
  for (const auto& [m, p] : s.uses) {
    std::vector<std::string> presets;
    for (const PresetInfo& pr : m->presets) presets.emplace_back(pr.name);
    if (presets.empty()) presets.emplace_back();
    std::vector<std::string> values;
    for (const auto& pr : presets)
      values.push_back(format_value(get_parameter(method_defaults(m->name, pr), s.name)));
    const bool same = std::all_of(values.begin(), values.end(), [&](const auto& v) { return v == values[0]; });
    if (same) {
      parts.push_back(std::string(m->name) + " " + values[0]);
    } else {
      for (std::size_t i = 0; i < presets.size(); ++i)
        parts.push_back(std::string(m->name) + " " + presets[i] + " " + values[i]);
    }
  }
  return join(parts);
}

// One text if all methods agree, else "m1, m2: text; m3: other text".
template <class Get>
std::string per_method(const Shared& s, Get get) {
  std::vector<std::pair<std::string, std::vector<std::string>>> groups;  // text, methods
  for (const auto& [m, p] : s.uses) {
    const std::string t = get(*p);
    auto it = std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == t; });
    if (it == groups.end()) it = groups.insert(groups.end(), {t, {}});
    it->second.emplace_back(m->name);
  }
  if (groups.size() == 1) return groups[0].first;
  std::vector<std::string> parts;
  for (const auto& [text, names] : groups) parts.push_back(join(names) + ": " + text);
  return join(parts, "; ");
}

std::string help_text(const Shared& s) {
  const ParameterInfo& first = *s.uses.front().second;
  std::string help = per_method(s, [](const ParameterInfo& p) {
    std::string t = std::string(p.doc);
    if (!p.unit.empty()) t += " (" + std::string(p.unit) + ")";
    return t;
  });
  if (first.kind == ParameterKind::Real || first.kind == ParameterKind::Integer)
    help += ". Range " + per_method(s, [](const ParameterInfo& p) { return p.range.text(); });
  if (!first.applies_when.empty()) help += ". Only with " + std::string(first.applies_when);
  help += ". Default: " + defaults_text(s);
  return help;
}

}  // namespace

void MethodArguments::add_to(CLI::App* app, bool with_auto) {
  std::vector<std::string> names, presets;
  for (const MethodInfo& m : methods()) {
    names.emplace_back(m.name);
    for (const PresetInfo& p : m.presets)
      if (std::find(presets.begin(), presets.end(), p.name) == presets.end()) presets.emplace_back(p.name);
  }
  method_option_ = app->add_option("--method", method_, "Denoising method (see 'meshdenoise methods')")
      ->check(CLI::IsMember(names))->group("Method");
  preset_ = presets.empty() ? "" : presets.front();
  std::string help =
      "Parameter preset of the methods that have them (aso: cad for sharp features, smooth for "
      "organic shapes and scans); explicit options override it";
  if (with_auto) {
    presets.insert(presets.begin(), "auto");
    presets.emplace_back("defaults");
    preset_ = "auto";
    help += ". Default auto, for every method: parameters chosen from the mesh's estimated "
            "noise level and feature score (docs/methods/auto.md); defaults: the method's plain "
            "defaults (aso: cad), as batch uses them";
  }
  preset_option_ = app->add_option("--preset", preset_, help)
                       ->check(CLI::IsMember(presets))->group("Method");

  const std::string group = "Method parameters (each applies to the methods named in its help)";
  for (const Shared& s : shared_parameters()) {
    const ParameterInfo& p = *s.uses.front().second;
    std::vector<std::string> owners;
    for (const auto& use : s.uses) owners.emplace_back(use.first->name);
    const std::string help = help_text(s) + ". Methods: " + join(owners) + ".";
    CLI::Option* opt = nullptr;
    if (p.kind == ParameterKind::Flag) {
      opt = app->add_flag("--" + s.name, flags_[s.name], help);
    } else {
      opt = app->add_option("--" + s.name, values_[s.name], help)->default_str("");
      if (p.kind == ParameterKind::Choice) {
        std::vector<std::string> choices(p.choices.begin(), p.choices.end());
        opt->check(CLI::IsMember(choices));
      } else {
        opt->type_name(p.kind == ParameterKind::Integer ? "INT" : "FLOAT");
      }
    }
    given_[s.name] = opt->group(group);
  }
}

bool MethodArguments::method_pinned() const {
  if (method_option_ && method_option_->count() > 0) return true;
  // A parameter every method has (unfold) applies whichever method auto ends with.
  const auto everywhere = [](const std::string& name) {
    return std::all_of(methods().begin(), methods().end(),
                       [&](const MethodInfo& m) { return find_parameter(m, name) != nullptr; });
  };
  return std::any_of(given_.begin(), given_.end(), [&](const auto& g) {
    return g.second->count() > 0 && !everywhere(g.first);
  });
}

std::string MethodArguments::preset() const {
  if (is_auto() || preset_ == "defaults") return preset_;
  return method_info(method_).presets.empty() ? std::string() : preset_;
}

MethodOptions MethodArguments::build() const {
  const MethodInfo& m = method_info(method_);
  const bool any_method = is_auto() || preset_ == "defaults";
  if (preset_option_->count() > 0 && m.presets.empty() && !any_method)
    throw UsageError("--preset " + preset_ + " does not apply to --method " + method_ +
                     " (it has no presets; auto and defaults apply to every method)");
  return build(method_defaults(method_, any_method ? std::string() : preset()));
}

MethodOptions MethodArguments::build(const MethodOptions& base) const {
  const MethodInfo& m = method_info(method_);
  MethodOptions options = base;
  std::vector<std::string> given;
  for (const auto& [name, opt] : given_) {
    if (opt->count() == 0) continue;
    if (!find_parameter(m, name)) {
      std::vector<std::string> owners;
      for (const MethodInfo& other : methods())
        if (find_parameter(other, name)) owners.emplace_back(other.name);
      throw UsageError("--" + name + " does not apply to --method " + method_ +
                       " (it applies to: " + join(owners) + ")");
    }
    try {
      if (flags_.count(name)) set_parameter(options, name, true);
      else set_parameter_text(options, name, values_.at(name));
    } catch (const InvalidParameterError& e) {
      throw UsageError("invalid value for --" + name + ": " + e.what());
    }
    given.push_back(name);
  }
  for (const auto& name : given)
    if (!parameter_applies(options, name))
      throw UsageError("--" + name + " applies only with --" +
                       std::string(find_parameter(m, name)->applies_when));
  validate_as_usage([&] { validate(options); });
  return options;
}

MainParameters main_parameters(const MethodOptions& options, const Vertices& V, const Faces& F) {
  const MethodInfo& m = method_info(method_name(options));
  auto value = [&](std::string_view name) -> std::optional<double> {
    if (!find_parameter(m, name)) return std::nullopt;
    return std::get<double>(get_parameter(options, name));
  };
  MainParameters p{value("alpha"), value("sigma"), value("penalty"), std::nullopt};
  if (p.alpha) p.alpha_bbox = alpha_bbox_equivalent(*p.alpha, V, F);
  return p;
}

}  // namespace meshdenoise::cli
