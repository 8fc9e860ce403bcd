// method_parameters_json: every field of a method's options, enums by the CLI's option values.
// The names repeat cmd_denoise.cpp's tables; the benchmark reports use them without the CLI.
#include <map>
#include <string>
#include <variant>

#include "meshdenoise_tools/json.h"

namespace meshdenoise::tools {

namespace {

const std::map<std::string, RegularizerOperator> kOperators = {
    {"second-order", RegularizerOperator::SecondOrder},
    {"gradient", RegularizerOperator::Gradient},
    {"laplace", RegularizerOperator::Laplace}};
const std::map<std::string, VertexUpdateScheme> kSchemes = {
    {"zhang", VertexUpdateScheme::Zhang2018}, {"sun", VertexUpdateScheme::Sun2007}};
const std::map<std::string, LinearSolver> kSolvers = {{"cg", LinearSolver::ConjugateGradient},
                                                      {"cholesky", LinearSolver::Cholesky}};

template <class Map, class Value>
std::string name_of(const Map& map, Value value) {
  for (const auto& [name, v] : map)
    if (v == value) return name;
  return "?";
}

JsonObject vertex_json(const VertexUpdateOptions& v) {
  JsonObject j;
  j.add("scheme", name_of(kSchemes, v.scheme)).add("iterations", v.iterations);
  if (v.scheme == VertexUpdateScheme::Zhang2018) j.add("fidelity", v.fidelity);
  return j;
}

struct Visitor {
  JsonObject& j;
  void operator()(const AsoOptions& o) const {
    j.add("alpha", o.alpha).add("sigma", o.sigma).add("penalty", o.penalty)
        .add("max_iterations", o.max_iterations).add("tolerance", o.tolerance)
        .add("dynamic_weights", o.dynamic_weights).add("anisotropic", o.anisotropic)
        .add("operator", name_of(kOperators, o.regularizer)).add("solver", name_of(kSolvers, o.solver))
        .add("vertex_update", vertex_json(o.vertex));
  }
  void operator()(const TvOptions& o) const {
    j.add("alpha", o.alpha).add("penalty", o.penalty).add("max_iterations", o.max_iterations)
        .add("tolerance", o.tolerance).add("solver", name_of(kSolvers, o.solver))
        .add("vertex_update", vertex_json(o.vertex));
  }
  void operator()(const BnfLocalOptions& o) const {
    j.add("sigma_s", o.sigma_s).add("sigma_c", o.sigma_c).add("normal_iterations", o.normal_iterations)
        .add("vertex_update", vertex_json(o.vertex));
  }
  void operator()(const BnfGlobalOptions& o) const {
    j.add("lambda", o.lambda).add("sigma_s", o.sigma_s).add("sigma_c", o.sigma_c)
        .add("vertex_update", vertex_json(o.vertex));
  }
  void operator()(const L0Options& o) const {
    j.add("lambda", o.lambda).add("beta_min", o.beta_min).add("beta_max", o.beta_max)
        .add("beta_rate", o.beta_rate).add("regularizer", o.regularizer)
        .add("update_operator", o.update_operator);
  }
  void operator()(const RhmOptions& o) const {
    j.add("iterations", o.iterations).add("radius", o.radius).add("sigma_s", o.sigma_s)
        .add("fairing", o.fairing).add("fairing_decay", o.fairing_decay)
        .add("vertex_iterations", o.vertex_iterations);
  }
};

}  // namespace

JsonObject method_parameters_json(const MethodOptions& options) {
  JsonObject j;
  std::visit(Visitor{j}, options);
  return j;
}

}  // namespace meshdenoise::tools
