#include "meshdenoise/methods.h"

#include <type_traits>
#include <utility>

#include "meshdenoise/errors.h"

namespace meshdenoise {
namespace {

template <class O>
MethodInfo info_of() {
  MethodInfo m{O::method, O::title, {}, {}};
  if constexpr (requires { O::presets(); })
    for (const auto& p : O::presets()) m.presets.push_back({p.name, p.doc});
  for (const auto& p : O::parameters()) m.parameters.push_back(p.info);
  return m;
}

template <std::size_t... I>
std::vector<MethodInfo> all_methods(std::index_sequence<I...>) {
  return {info_of<std::variant_alternative_t<I, MethodOptions>>()...};
}

template <class O>
const Parameter<O>& lookup(std::string_view name) {
  for (const auto& p : O::parameters())
    if (p.info.name == name) return p;
  std::string names;
  for (const auto& p : O::parameters()) names += (names.empty() ? "" : ", ") + std::string(p.info.name);
  throw InvalidParameterError("method " + std::string(O::method) + " has no parameter '" + std::string(name) +
                              "' (it has: " + names + ")");
}

template <std::size_t I = 0>
MethodOptions defaults_by_index(std::size_t index) {
  if constexpr (I < std::variant_size_v<MethodOptions>) {
    if (index == I) return std::variant_alternative_t<I, MethodOptions>{};
    return defaults_by_index<I + 1>(index);
  } else {
    throw InvalidParameterError("no such method");
  }
}

}  // namespace

const std::vector<MethodInfo>& methods() {
  static const std::vector<MethodInfo> all =
      all_methods(std::make_index_sequence<std::variant_size_v<MethodOptions>>());
  return all;
}

const MethodInfo& method_info(std::string_view name) {
  std::string names;
  for (const MethodInfo& m : methods()) {
    if (m.name == name) return m;
    names += (names.empty() ? "" : ", ") + std::string(m.name);
  }
  throw InvalidParameterError("unknown method '" + std::string(name) + "' (expected " + names + ")");
}

const ParameterInfo* find_parameter(const MethodInfo& method, std::string_view name) {
  for (const ParameterInfo& p : method.parameters)
    if (p.name == name) return &p;
  return nullptr;
}

const UnfoldOptions& unfold_options(const MethodOptions& options) {
  return std::visit([](const auto& o) -> const UnfoldOptions& { return o.unfold; }, options);
}

UnfoldOptions& unfold_options(MethodOptions& options) {
  return std::visit([](auto& o) -> UnfoldOptions& { return o.unfold; }, options);
}

std::string_view method_name(const MethodOptions& options) {
  return std::visit([](const auto& o) { return o.method; }, options);
}

MethodOptions method_defaults(std::string_view name, std::string_view preset) {
  const MethodInfo& m = method_info(name);
  MethodOptions options = defaults_by_index(static_cast<std::size_t>(&m - methods().data()));
  if (preset.empty()) return options;
  std::string names;
  for (const PresetInfo& p : m.presets) names += (names.empty() ? "" : ", ") + std::string(p.name);
  bool found = false;
  std::visit(
      [&](auto& o) {
        using O = std::decay_t<decltype(o)>;
        if constexpr (requires { O::presets(); })
          for (const auto& p : O::presets())
            if (p.name == preset) {
              o = p.options;
              found = true;
            }
      },
      options);
  if (!found)
    throw InvalidParameterError(std::string(name) + ": unknown preset '" + std::string(preset) +
                                "' (" + (names.empty() ? "it has none" : "expected " + names) + ")");
  return options;
}

ParameterValue get_parameter(const MethodOptions& options, std::string_view name) {
  return std::visit(
      [&](const auto& o) { return lookup<std::decay_t<decltype(o)>>(name).get(o); }, options);
}

void set_parameter(MethodOptions& options, std::string_view name, const ParameterValue& value) {
  std::visit(
      [&](auto& o) {
        using O = std::decay_t<decltype(o)>;
        const Parameter<O>& p = lookup<O>(name);
        check_parameter_value(p.info, value, O::method);
        p.set(o, value);
      },
      options);
}

void set_parameter_text(MethodOptions& options, std::string_view name, std::string_view text) {
  std::visit(
      [&](auto& o) {
        using O = std::decay_t<decltype(o)>;
        const Parameter<O>& p = lookup<O>(name);
        p.set(o, parse_parameter_value(p.info, text, O::method));
      },
      options);
}

bool parameter_applies(const MethodOptions& options, std::string_view name) {
  return std::visit(
      [&](const auto& o) {
        const auto& p = lookup<std::decay_t<decltype(o)>>(name);
        return !p.applies || p.applies(o);
      },
      options);
}

void validate(const MethodOptions& options) {
  std::visit([](const auto& o) { o.validate(); }, options);
}

}  // namespace meshdenoise
