// method_parameters_json from the library's parameter tables: one member per parameter, named
// by its snake_name, so the bench reports and `denoise --json` spell parameters as the CLI does.
#include <string>
#include <variant>

#include "meshdenoise/methods.h"
#include "meshdenoise_tools/json.h"

namespace meshdenoise::tools {

JsonObject method_parameters_json(const MethodOptions& options) {
  JsonObject j;
  for (const ParameterInfo& p : method_info(method_name(options)).parameters) {
    const std::string key = snake_name(p.name);
    if (!parameter_applies(options, p.name)) {
      j.add_null(key);
      continue;
    }
    const ParameterValue v = get_parameter(options, p.name);
    if (const auto* d = std::get_if<double>(&v)) {
      if (p.kind == ParameterKind::Integer) j.add(key, static_cast<int>(*d));
      else j.add(key, *d);
    } else if (const auto* b = std::get_if<bool>(&v)) {
      j.add(key, *b);
    } else {
      j.add(key, std::get<std::string>(v));
    }
  }
  return j;
}

}  // namespace meshdenoise::tools
