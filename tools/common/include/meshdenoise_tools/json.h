// A small JSON writer (the CLI's --json output, the benchmark's results.json) and the JSON form
// of a method's options.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "meshdenoise/denoise.h"

namespace meshdenoise::tools {

/// One JSON object, members in insertion order. Strings are escaped; doubles are printed with 17
/// significant digits (round-trip exact); NaN and infinities become null.
class JsonObject {
 public:
  JsonObject& add(std::string_view key, double value);
  JsonObject& add(std::string_view key, int value);
  JsonObject& add(std::string_view key, std::uint64_t value);
  JsonObject& add(std::string_view key, bool value);
  JsonObject& add(std::string_view key, std::string_view value);
  JsonObject& add(std::string_view key, const char* value) { return add(key, std::string_view(value)); }
  JsonObject& add(std::string_view key, const std::string& value) { return add(key, std::string_view(value)); }
  /// null when the value is empty (a parameter that does not apply).
  JsonObject& add(std::string_view key, const std::optional<double>& value);
  JsonObject& add(std::string_view key, const JsonObject& value);
  JsonObject& add_null(std::string_view key);
  /// A JSON array of objects.
  JsonObject& add(std::string_view key, const std::vector<JsonObject>& items);
  /// The object on one line, without a trailing newline.
  std::string str() const;

 private:
  std::vector<std::pair<std::string, std::string>> members_;  // key, encoded value
};

std::string json_escape(std::string_view text);  ///< quoted JSON string
std::string json_number(double value);           ///< 17 significant digits, or null

/// Every parameter of the method by its JSON name (snake_name of the CLI name), enums by their
/// names, null where the parameter does not apply (meshdenoise/methods.h).
JsonObject method_parameters_json(const MethodOptions& options);

}  // namespace meshdenoise::tools
