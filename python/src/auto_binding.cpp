// md.denoise(preset="auto"): a choose_options() result as Python values. Returns {"method": the
// method chosen (another than the one asked for where the trial switched), "parameters":
// {snake_name: value} of the fields auto set (those that differ from its defaults), "reason":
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
    // Auto sets numbers only (integers as whole doubles).
    const double d = std::get<double>(v);
    if (p.kind == ParameterKind::Integer) chosen[py::str(snake_name(p.name))] = static_cast<long>(d);
    else chosen[py::str(snake_name(p.name))] = d;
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
