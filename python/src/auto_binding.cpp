// md.denoise(preset="auto"): the rule of choose_options() on estimates md.info() already made, so
// this file needs no array conversion. Returns {"parameters": {snake_name: value} of the fields the
// rule set, "reason": str}; md.denoise passes the parameters as keywords under the caller's own.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <variant>

#include "meshdenoise/choose_options.h"
#include "meshdenoise/methods.h"
#include "meshdenoise/parameters.h"

namespace py = pybind11;

namespace meshdenoise {
namespace {

// None estimates (md.info of a mesh too small to fit) stand for no estimate: samples 0.
py::dict py_choose_options(std::optional<double> noise_level, std::optional<double> feature_score,
                           const std::string& method) {
  MeshEstimate e;
  if (noise_level && feature_score) {
    e.noise_level = *noise_level;
    e.feature_score = *feature_score;
    e.samples = 1;
  }
  const AutoChoice c = choose_options(e, method);
  const MethodOptions defaults = method_defaults(method);
  py::dict chosen;
  for (const ParameterInfo& p : method_info(method).parameters) {
    const ParameterValue v = get_parameter(c.options, p.name);
    if (v == get_parameter(defaults, p.name)) continue;
    // The rules set numbers only (integers as whole doubles).
    const double d = std::get<double>(v);
    if (p.kind == ParameterKind::Integer) chosen[py::str(snake_name(p.name))] = static_cast<long>(d);
    else chosen[py::str(snake_name(p.name))] = d;
  }
  py::dict out;
  out["parameters"] = chosen;
  out["reason"] = c.reason;
  return out;
}

}  // namespace

void register_auto(py::module_& m) {
  m.def("choose_options", &py_choose_options, py::arg("noise_level"), py::arg("feature_score"),
        py::arg("method"), "The auto preset's parameters for these estimates (choose_options).");
}

}  // namespace meshdenoise
