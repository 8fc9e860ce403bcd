// Method parameters on the command line, derived from the library's parameter tables
// (meshdenoise/methods.h): one --name option per parameter name, its help, type and choices.
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <string>

#include "cli_common.h"
#include "meshdenoise/methods.h"

namespace meshdenoise::cli {

/// What the user typed for the method and its parameters.
class MethodArguments {
 public:
  /// Adds --method, --preset and one option per parameter name of any method to `app`. With
  /// `with_auto` the preset "auto" (every method: parameters chosen from the mesh,
  /// meshdenoise/choose_options.h) is offered and is the default.
  void add_to(CLI::App* app, bool with_auto = false);
  /// The options of the chosen method: its defaults (or preset), then every given parameter.
  /// Throws UsageError for a parameter that the method lacks or that does not apply, and for an
  /// invalid value (naming the option). With preset auto the base is the method's defaults:
  /// call it before reading the mesh to check the arguments, then build(choice.options).
  MethodOptions build() const;
  /// The given parameters on top of `base` (the auto choice for the mesh), checked as build().
  MethodOptions build(const MethodOptions& base) const;

  const std::string& method() const { return method_; }
  /// The preset used ("auto", "defaults", a method preset), or empty for a method without presets.
  std::string preset() const;
  /// True when the parameters are to come from choose_options().
  bool is_auto() const { return preset_ == "auto"; }
  /// True when --method or a parameter of the method (not one every method has, as --unfold)
  /// was given: auto then keeps the method instead of switching to another one where it wins
  /// (SelectMethods::All).
  bool method_pinned() const;

 private:
  std::string method_ = "aso";
  std::string preset_;
  CLI::Option* preset_option_ = nullptr;
  CLI::Option* method_option_ = nullptr;
  std::map<std::string, std::string> values_;  // value parameters, by name
  std::map<std::string, bool> flags_;          // flag parameters, by name
  std::map<std::string, CLI::Option*> given_;  // every parameter option, by name
};


}  // namespace meshdenoise::cli
