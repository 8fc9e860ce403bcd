// One description per method parameter. Every options struct lists its fields once, in its own
// header, as a table of Parameter entries (name, symbol, unit, range, meaning); the default is the
// field's initialiser. The CLI flags and help (--name), the bench manifest keys (name=value), the
// JSON of `denoise --json` (name with '-' as '_'), validate(), the docs tables and the Python
// keywords are all derived from these tables, so a name, default or range is written only once.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "meshdenoise/enum_names.h"

namespace meshdenoise {

enum class ParameterKind {
  Real,     ///< double
  Integer,  ///< int
  Flag,     ///< bool; every flag defaults to false, so that "--flag" turns it on
  Choice,   ///< an enum, by the names of its EnumNames
};

/// The interval of a numeric parameter; each end open or closed.
struct Range {
  double min = 0, max = 0;
  bool min_open = false, max_open = false;

  bool contains(double value) const;
  std::string text() const;  ///< "(0, 1e8]"
};
constexpr Range closed(double min, double max) { return {min, max, false, false}; }
constexpr Range open_closed(double min, double max) { return {min, max, true, false}; }
constexpr Range closed_open(double min, double max) { return {min, max, false, true}; }
constexpr Range open(double min, double max) { return {min, max, true, true}; }

/// A parameter's value: Real and Integer as double, Flag as bool, Choice as its name.
using ParameterValue = std::variant<double, bool, std::string>;

/// What users and documentation see of a parameter.
struct ParameterInfo {
  /// Lower case with '-': CLI --name, manifest name=, JSON and Python name with '_'.
  std::string_view name{};
  /// The paper's symbol, or empty.
  std::string_view symbol{};
  /// One line: what it does and which way to turn it.
  std::string_view doc{};
  /// Unit or normalisation of the value, or empty for plain numbers.
  std::string_view unit{};
  /// Numeric kinds only. Cross-field constraints are checked by the struct's validate().
  Range range{};
  /// Set by the table builders from the field's type.
  ParameterKind kind = ParameterKind::Real;
  /// Choice only: the enum's names, from EnumNames.
  std::vector<std::string_view> choices{};
  /// Empty if the parameter always applies, else the condition in words
  /// ("vertex-update zhang"). A parameter that does not apply is ignored and reported as null.
  std::string_view applies_when{};
};

/// JSON and Python spelling of a parameter name: '-' becomes '_'.
std::string snake_name(std::string_view name);
/// Shortest exact text of a number for help, docs and messages ("1e-05" -> "1e-5").
std::string format_number(double value);
/// "4", "true", "zhang".
std::string format_value(const ParameterValue& value);

/// A field of Options with its description and type-erased access.
template <class Options>
struct Parameter {
  ParameterInfo info;
  std::function<ParameterValue(const Options&)> get;
  std::function<void(Options&, const ParameterValue&)> set;  ///< value already checked
  std::function<bool(const Options&)> applies;               ///< empty: always
};

namespace detail {

template <class M>
constexpr ParameterKind kind_of() {
  if constexpr (std::is_same_v<M, bool>) return ParameterKind::Flag;
  else if constexpr (std::is_same_v<M, int>) return ParameterKind::Integer;
  else if constexpr (std::is_same_v<M, double>) return ParameterKind::Real;
  else {
    static_assert(std::is_enum_v<M>, "parameter fields are double, int, bool or an enum");
    return ParameterKind::Choice;
  }
}

template <class M>
ParameterValue to_value(const M& m) {
  if constexpr (std::is_enum_v<M>) return std::string(enum_name(m));
  else if constexpr (std::is_same_v<M, bool>) return m;
  else return static_cast<double>(m);
}

template <class M>
M from_value(const ParameterValue& v) {
  if constexpr (std::is_enum_v<M>) return *enum_from_name<M>(std::get<std::string>(v));
  else if constexpr (std::is_same_v<M, bool>) return std::get<bool>(v);
  else return static_cast<M>(std::get<double>(v));
}

}  // namespace detail

/// The table entry of field `member` of Options.
template <class Options, class M>
Parameter<Options> parameter(M Options::*member, ParameterInfo info) {
  info.kind = detail::kind_of<M>();
  if constexpr (std::is_enum_v<M>)
    info.choices.assign(EnumNames<M>::names.begin(), EnumNames<M>::names.end());
  return {std::move(info), [member](const Options& o) { return detail::to_value(o.*member); },
          [member](Options& o, const ParameterValue& v) { o.*member = detail::from_value<M>(v); },
          {}};
}

/// The entries of a nested options struct (Options::*sub), e.g. the vertex stage of a method.
template <class Options, class Sub>
void append_nested(std::vector<Parameter<Options>>& table, Sub Options::*sub,
                   const std::vector<Parameter<Sub>>& nested) {
  for (const Parameter<Sub>& p : nested) {
    Parameter<Options> q{p.info, [sub, get = p.get](const Options& o) { return get(o.*sub); },
                         [sub, set = p.set](Options& o, const ParameterValue& v) { set(o.*sub, v); },
                         {}};
    if (p.applies) q.applies = [sub, applies = p.applies](const Options& o) { return applies(o.*sub); };
    table.push_back(std::move(q));
  }
}

/// A named set of options (a method's preset).
template <class Options>
struct Preset {
  std::string_view name{};
  std::string_view doc{};
  Options options;
};

/// Checks that `value` suits `info`: the kind, an integer for Integer, the range, a known choice.
/// Throws InvalidParameterError "<owner>: <name> = <value> ...".
void check_parameter_value(const ParameterInfo& info, const ParameterValue& value,
                           std::string_view owner);
/// Parses text as a value of `info`'s kind ("4", "1e-3", "true"/"false", a choice name) and
/// checks it as check_parameter_value does. Throws InvalidParameterError.
ParameterValue parse_parameter_value(const ParameterInfo& info, std::string_view text,
                                     std::string_view owner);

/// Every field of `options` within its range (the table's part of validate()).
/// Throws InvalidParameterError naming owner and parameter.
template <class Options>
void check_parameters(const Options& options, std::string_view owner) {
  for (const Parameter<Options>& p : Options::parameters())
    check_parameter_value(p.info, p.get(options), owner);
}

}  // namespace meshdenoise
