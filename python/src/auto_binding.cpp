// md.denoise(preset="auto"): a choose_options() result as Python values. Returns {"method": the
// method chosen (another than the one asked for where the trial switched), "parameters":
// {snake_name: value} of the fields auto set (those that differ from its defaults: numbers, and
// ASO's norm where the method level took the quadratic one), "reason":
// str, "noise_level", "feature_score" (None when the mesh was too small to measure)}; md.denoise
// passes the parameters as keywords under the caller's own.
#include <pybind11/pybind11.h>

#include <string>
#include <variant>

#include "meshdenoise/choose_options.h"
#include "meshdenoise/methods.h"
#include "meshdenoise/parameters.h"

namespace py = pybind11;

namespace meshdenoise {

py::dict auto_choice_dict(const AutoChoice& c) {
  // The method auto ended with: the one asked for, or another where the trial switched.
  const std::string method(method_name(c.options));
  const MethodOptions defaults = method_defaults(method);
  py::dict chosen;
  for (const ParameterInfo& p : method_info(method).parameters) {
    const ParameterValue v = get_parameter(c.options, p.name);
    if (v == get_parameter(defaults, p.name)) continue;
    // Numbers (integers as whole doubles) and, at the method level, ASO's norm (a choice).
    const py::str key(snake_name(p.name));
    if (const std::string* s = std::get_if<std::string>(&v)) chosen[key] = *s;
    else if (const bool* b = std::get_if<bool>(&v)) chosen[key] = *b;
    else if (p.kind == ParameterKind::Integer) chosen[key] = static_cast<long>(std::get<double>(v));
    else chosen[key] = std::get<double>(v);
  }
  const bool measured = c.estimate.samples > 0;
  py::dict out;
  out["method"] = method;
  out["parameters"] = chosen;
  out["reason"] = c.reason;
  out["noise_level"] = measured ? py::object(py::float_(c.estimate.noise_level)) : py::none();
  out["feature_score"] = measured ? py::object(py::float_(c.estimate.feature_score)) : py::none();
  return out;
}

}  // namespace meshdenoise
