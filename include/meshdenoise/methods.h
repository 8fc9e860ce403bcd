// The methods behind denoise() and their parameters, by name. Everything here is derived from the
// options structs' own tables (AsoOptions::parameters() and the others), so the CLI, the bench
// manifests, the JSON output and the Python module see the same names, defaults and ranges.
#pragma once

#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "meshdenoise/aso.h"
#include "meshdenoise/bilateral.h"
#include "meshdenoise/l0.h"
#include "meshdenoise/parameters.h"
#include "meshdenoise/rhm.h"
#include "meshdenoise/tv.h"

namespace meshdenoise {

/// The method and its parameters; the alternative chosen selects the method.
using MethodOptions =
    std::variant<AsoOptions, BnfLocalOptions, BnfGlobalOptions, TvOptions, L0Options, RhmOptions>;

struct PresetInfo {
  std::string_view name, doc;
};

/// A method as users see it.
struct MethodInfo {
  std::string_view name;   ///< "aso", "bnf-local", ...: the options struct's `method`
  std::string_view title;  ///< one line with the reference
  std::vector<PresetInfo> presets;         ///< empty if none; the first gives the defaults
  std::vector<ParameterInfo> parameters;   ///< in table order
};

/// Every method, in MethodOptions order.
const std::vector<MethodInfo>& methods();
/// The method called `name`. Throws InvalidParameterError listing the names.
const MethodInfo& method_info(std::string_view name);
/// The parameter `name` of method `method`, or nullptr.
const ParameterInfo* find_parameter(const MethodInfo& method, std::string_view name);

std::string_view method_name(const MethodOptions& options);
/// The fold repair of whichever method `options` holds (every method has one).
const UnfoldOptions& unfold_options(const MethodOptions& options);
UnfoldOptions& unfold_options(MethodOptions& options);
/// Default options of a method, or those of one of its presets (empty: the defaults).
/// Throws InvalidParameterError for an unknown method or preset.
MethodOptions method_defaults(std::string_view name, std::string_view preset = {});

/// Current value of parameter `name`. Throws InvalidParameterError if the method has none.
ParameterValue get_parameter(const MethodOptions& options, std::string_view name);
/// Sets parameter `name` after checking kind and range. Throws InvalidParameterError naming the
/// method and parameter: unknown name (listing the method's parameters), wrong kind, out of range.
void set_parameter(MethodOptions& options, std::string_view name, const ParameterValue& value);
/// set_parameter from text ("4", "1e-3", "true", "zhang").
void set_parameter_text(MethodOptions& options, std::string_view name, std::string_view text);
/// False when the parameter has an applies_when condition that `options` does not meet.
bool parameter_applies(const MethodOptions& options, std::string_view name);
/// The method's validate(): every parameter in range plus its cross-field constraints.
void validate(const MethodOptions& options);

}  // namespace meshdenoise
