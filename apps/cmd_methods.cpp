// meshdenoise methods [METHOD] [--json | --markdown]: every method's parameters with default,
// range, unit and meaning, straight from the library's tables. --markdown prints the tables that
// docs/methods/*.md embed (a test keeps them equal).
#include <iostream>
#include <memory>

#include "cli_common.h"
#include "meshdenoise/methods.h"

namespace meshdenoise::cli {

namespace {

struct State {
  std::string method;
  bool json = false, markdown = false;
};

std::string default_text(const MethodInfo& m, const ParameterInfo& p) {
  if (m.presets.empty()) return format_value(get_parameter(method_defaults(m.name), p.name));
  std::string out;
  bool same = true;
  const std::string first = format_value(get_parameter(method_defaults(m.name), p.name));
  for (const PresetInfo& pr : m.presets) {
    const std::string v = format_value(get_parameter(method_defaults(m.name, pr.name), p.name));
    same = same && v == first;
    out += (out.empty() ? "" : " / ") + v;
  }
  return same ? first : out;
}

std::string range_text(const ParameterInfo& p) {
  switch (p.kind) {
    case ParameterKind::Real:
    case ParameterKind::Integer: return p.range.text();
    case ParameterKind::Flag: return "flag";
    case ParameterKind::Choice: {
      std::string out;
      for (std::string_view c : p.choices) out += (out.empty() ? "" : ", ") + std::string(c);
      return out;
    }
  }
  return "";
}

}  // namespace

std::string method_markdown(const MethodInfo& m) {
  std::string presets;
  for (const PresetInfo& p : m.presets) presets += (presets.empty() ? "" : " / ") + std::string(p.name);
  std::string s = "| option | symbol | default" + (presets.empty() ? "" : " (" + presets + ")") +
                  " | range | meaning |\n|---|---|---|---|---|\n";
  for (const ParameterInfo& p : m.parameters) {
    std::string meaning(p.doc);
    if (!p.unit.empty()) meaning += "; unit: " + std::string(p.unit);
    if (!p.applies_when.empty()) meaning += "; only with " + std::string(p.applies_when);
    for (std::size_t i = meaning.find('|'); i != std::string::npos; i = meaning.find('|', i + 2))
      meaning.replace(i, 1, "\\|");
    s += "| `--" + std::string(p.name) + "` | " + std::string(p.symbol) + " | " +
         default_text(m, p) + " | " + range_text(p) + " | " + meaning + " |\n";
  }
  return s;
}

Command register_methods(CLI::App& parent) {
  auto st = std::make_shared<State>();
  CLI::App* sub = parent.add_subcommand(
      "methods", "List the denoising methods and every parameter's default, range and meaning");
  sub->add_option("method", st->method, "Only this method");
  auto* json = sub->add_flag("--json", st->json, "One JSON object per method, one per line");
  sub->add_flag("--markdown", st->markdown, "Markdown tables, as in docs/methods/")->excludes(json);

  auto run = [st]() -> int {
    std::vector<const MethodInfo*> list;
    for (const MethodInfo& m : methods())
      if (st->method.empty() || m.name == st->method) list.push_back(&m);
    if (list.empty()) method_info(st->method);  // throws, naming the known methods
    for (const MethodInfo* m : list) {
      if (st->json) {
        JsonObject j;
        j.add("method", m->name).add("title", m->title);
        std::string presets;
        for (const PresetInfo& p : m->presets) presets += (presets.empty() ? "" : ",") + std::string(p.name);
        j.add("presets", presets);
        for (const ParameterInfo& p : m->parameters) {
          JsonObject q;
          q.add("symbol", p.symbol).add("default", default_text(*m, p)).add("range", range_text(p))
              .add("unit", p.unit).add("doc", p.doc).add("applies_when", p.applies_when);
          j.add(snake_name(p.name), q);
        }
        print_json(j);
      } else if (st->markdown) {
        std::cout << "### " << m->name << ": " << m->title << "\n\n" << method_markdown(*m) << "\n";
      } else {
        std::cout << m->name << ": " << m->title << "\n";
        for (const ParameterInfo& p : m->parameters)
          std::cout << "  --" << p.name << "  default " << default_text(*m, p) << ", "
                    << range_text(p) << ": " << p.doc << "\n";
      }
    }
    return 0;
  };
  return {sub, run};
}

}  // namespace meshdenoise::cli
