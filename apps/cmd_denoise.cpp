// meshdenoise denoise IN -o OUT [--method ...] [options]: one call of meshdenoise::denoise().
// Options that do not apply to the chosen method are a usage error rather than silently ignored;
// explicit flags override the ASO preset.
#include <algorithm>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "cli_common.h"
#include "meshdenoise/aso.h"
#include "meshdenoise/denoise.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/io.h"

namespace meshdenoise::cli {

namespace {

const std::vector<std::string> kMethods = {"aso", "bnf-local", "bnf-global", "tv", "l0", "rhm"};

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

// Everything the user may type; which fields are read depends on the method.
struct Args {
  std::string input, output;
  std::string method = "aso";
  std::string preset = "cad";
  double alpha = 0, sigma = 0, penalty = 0, tolerance = 0;
  int iterations = 0, normal_iterations = 0, vertex_iterations = 0;
  std::string vertex_update, op, solver;
  double vertex_fidelity = 0;
  bool fixed_weights = false, isotropic = false, fixed_operator = false;
  double lambda = 0, sigma_s = 0, sigma_c = 0;
  double radius = 0, fairing = 0, fairing_decay = 0;
  double beta_min = 0, beta_max = 0, beta_rate = 0, regularizer = 0;
  bool json = false, quiet = false, binary = false;
};

// An option and the methods it applies to.
struct Specific {
  CLI::Option* option;
  std::vector<std::string> methods;
};

struct State {
  Args args;
  std::vector<Specific> specific;
  std::map<std::string, CLI::Option*> options;  // by long name, for given()
  bool given(const std::string& name) const { return options.at(name)->count() > 0; }
};

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

std::string vertex_defaults() {
  const AsoOptions aso = AsoOptions::preset("cad");
  const BnfLocalOptions bnf;
  std::ostringstream s;
  s << "aso " << name_of(kSchemes, aso.vertex.scheme) << " " << aso.vertex.iterations
    << ", tv " << name_of(kSchemes, TvOptions{}.vertex.scheme) << " " << TvOptions{}.vertex.iterations
    << ", bnf-local/bnf-global " << name_of(kSchemes, bnf.vertex.scheme) << " "
    << bnf.vertex.iterations;
  return s.str();
}

void register_options(CLI::App* sub, State& st) {
  Args& a = st.args;
  const AsoOptions cad = AsoOptions::preset("cad");
  const AsoOptions smooth = AsoOptions::preset("smooth");
  const TvOptions tv;
  const BnfLocalOptions bnfl;
  const BnfGlobalOptions bnfg;
  const L0Options l0;
  const RhmOptions rhm;

  auto add = [&](CLI::Option* opt, std::vector<std::string> methods) {
    st.options["--" + opt->get_lnames().front()] = opt;
    if (!methods.empty()) st.specific.push_back({opt, std::move(methods)});
    return opt;
  };
  // For options whose default depends on the method, the description lists the defaults.
  auto per_method = [](CLI::Option* opt) { return opt->default_str(""); };

  sub->add_option("input", a.input, "Noisy input mesh (.obj, .off, .ply, .stl)")
      ->required();
  sub->add_option("-o,--output", a.output, "Denoised output mesh; format by extension")->required();
  add(sub->add_option("--method", a.method, "Denoising method")
          ->check(CLI::IsMember(kMethods))->group("Method"), {});
  add(sub->add_flag("--json", a.json, "Print one JSON object with results and parameters on stdout"),
      {});
  add(sub->add_flag("-q,--quiet", a.quiet, "No summary, no progress display"), {});
  add(sub->add_flag("--binary", a.binary, "Write binary PLY/STL instead of ascii"), {});

  const std::string g_aso = "ASO (and TV) options";
  add(sub->add_option("--preset", a.preset,
                      "ASO parameter preset: cad (sharp features) or smooth (organic shapes, "
                      "scans); explicit options override it")
          ->check(CLI::IsMember({"cad", "smooth"}))->group(g_aso), {"aso"});
  add(per_method(sub->add_option(
          "--alpha", a.alpha,
          "alpha: fidelity weight at unit mean edge length; larger keeps more of the input. "
          "Default: aso cad " + fmt(cad.alpha) + ", aso smooth " + fmt(smooth.alpha) + ", tv " +
              fmt(tv.alpha)))->group(g_aso), {"aso", "tv"});
  add(per_method(sub->add_option(
          "--sigma", a.sigma,
          "sigma: width of the Gaussian edge weight on normal differences. Default: cad " +
              fmt(cad.sigma) + ", smooth " + fmt(smooth.sigma)))->group(g_aso), {"aso"});
  add(per_method(sub->add_option(
          "--penalty", a.penalty,
          "r: ALM penalty. Default: cad " + fmt(cad.penalty) + ", smooth " + fmt(smooth.penalty) +
              ", tv " + fmt(tv.penalty)))->group(g_aso), {"aso", "tv"});
  add(per_method(sub->add_option(
          "--tolerance", a.tolerance,
          "ALM stop when the mean squared normal change is below this. Default: cad " +
              fmt(cad.tolerance) + ", smooth " + fmt(smooth.tolerance) + ", tv " +
              fmt(tv.tolerance)))->group(g_aso), {"aso", "tv"});
  add(sub->add_flag("--fixed-weights", a.fixed_weights,
                    "Weights from the input normals only (no dynamic re-weighting; Fig. 2 ablation)")
          ->group(g_aso), {"aso"});
  add(sub->add_flag("--isotropic", a.isotropic,
                    "Unweighted operator (w = 1 everywhere) instead of the anisotropic one")
          ->group(g_aso), {"aso"});
  add(per_method(sub->add_option("--operator", a.op,
                                 "Regularizer operator: ASO's second-order, or the section 4.3 "
                                 "ablations gradient / laplace. Default: " +
                                     name_of(kOperators, cad.regularizer))
                     ->check(CLI::IsMember({"second-order", "gradient", "laplace"}))),
      {"aso"})->group(g_aso);
  add(per_method(sub->add_option("--solver", a.solver,
                                 "Linear solver of the normal step: cg or cholesky. Default: " +
                                     name_of(kSolvers, cad.solver))
                     ->check(CLI::IsMember({"cg", "cholesky"}))->group(g_aso)), {"aso", "tv"});

  const std::string g_iter = "Iterations and vertex update";
  add(per_method(sub->add_option(
          "--iterations", a.iterations,
          "K: main-loop iterations: ALM maximum for aso/tv, filter passes for bnf-local, outer "
          "iterations for rhm. Default: aso cad " + std::to_string(cad.max_iterations) +
              ", aso smooth " + std::to_string(smooth.max_iterations) + ", tv " +
              std::to_string(tv.max_iterations) + ", bnf-local " +
              std::to_string(bnfl.normal_iterations) + ", rhm " + std::to_string(rhm.iterations)))
          ->group(g_iter), {"aso", "tv", "bnf-local", "rhm"});
  add(per_method(sub->add_option("--normal-iterations", a.normal_iterations,
                                 "bnf-local: normal filtering passes (same as --iterations). "
                                 "Default " + std::to_string(bnfl.normal_iterations)))
          ->group(g_iter), {"bnf-local"});
  add(per_method(sub->add_option(
          "--vertex-iterations", a.vertex_iterations,
          "N: vertex update iterations (rhm: Sun steps per outer iteration, default " +
              std::to_string(rhm.vertex_iterations) + "). Default: " + vertex_defaults()))
          ->group(g_iter), {"aso", "tv", "bnf-local", "bnf-global", "rhm"});
  add(per_method(sub->add_option("--vertex-update", a.vertex_update,
                                 "Vertex update scheme: zhang (Zhang et al. 2018) or sun (Sun et "
                                 "al. 2007). Default: " + vertex_defaults())
                     ->check(CLI::IsMember({"zhang", "sun"}))->group(g_iter)),
      {"aso", "tv", "bnf-local", "bnf-global"});
  add(per_method(sub->add_option("--vertex-fidelity", a.vertex_fidelity,
                                 "zhang vertex update only: weight of |X - X0|^2. Default " +
                                     fmt(cad.vertex.fidelity))->group(g_iter)),
      {"aso", "tv", "bnf-local", "bnf-global"});

  const std::string g_base = "Baseline options";
  add(per_method(sub->add_option(
          "--lambda", a.lambda,
          "bnf-global: fidelity weight lambda (default " + fmt(bnfg.lambda) +
              "); l0: lambda as a multiple of mean edge length^2 x mean dihedral angle "
              "(default " + fmt(l0.lambda) + ")"))->group(g_base), {"bnf-global", "l0"});
  add(per_method(sub->add_option("--sigma-s", a.sigma_s,
                                 "sigma_s of the weight on normal differences. Default: "
                                 "bnf-local/bnf-global " + fmt(bnfl.sigma_s) + ", rhm (Tukey) " +
                                     fmt(rhm.sigma_s)))->group(g_base),
      {"bnf-local", "bnf-global", "rhm"});
  add(per_method(sub->add_option("--sigma-c", a.sigma_c,
                                 "sigma_c as a multiple of the mean distance between centroids of "
                                 "adjacent faces. Default " + fmt(bnfl.sigma_c)))->group(g_base),
      {"bnf-local", "bnf-global"});
  add(per_method(sub->add_option("--radius", a.radius,
                                 "rhm: neighbourhood radius in mean centroid distances. Default " +
                                     fmt(rhm.radius)))->group(g_base), {"rhm"});
  add(per_method(sub->add_option("--fairing", a.fairing,
                                 "rhm: initial isotropic fairing factor. Default " +
                                     fmt(rhm.fairing)))->group(g_base), {"rhm"});
  add(per_method(sub->add_option("--fairing-decay", a.fairing_decay,
                                 "rhm: fairing factor multiplier per iteration. Default " +
                                     fmt(rhm.fairing_decay)))->group(g_base), {"rhm"});
  add(per_method(sub->add_option("--beta-min", a.beta_min,
                                 "l0: starting beta. Default " + fmt(l0.beta_min)))->group(g_base),
      {"l0"});
  add(per_method(sub->add_option("--beta-max", a.beta_max,
                                 "l0: final beta. Default " + fmt(l0.beta_max)))->group(g_base),
      {"l0"});
  add(per_method(sub->add_option("--beta-rate", a.beta_rate,
                                 "l0: beta multiplier per round. Default " + fmt(l0.beta_rate)))
          ->group(g_base), {"l0"});
  add(sub->add_flag("--fixed-operator", a.fixed_operator,
                    "l0: compute the edge operator once from the input instead of every round")
          ->group(g_base), {"l0"});
  add(per_method(sub->add_option("--regularizer", a.regularizer,
                                 "l0: regulariser weight as a multiple of the mean dihedral "
                                 "angle. Default " + fmt(l0.regularizer)))->group(g_base), {"l0"});
}

// The vertex stage of the normal-filtering methods, with the user's overrides.
VertexUpdateOptions vertex_options(const State& st, VertexUpdateOptions v) {
  const Args& a = st.args;
  if (st.given("--vertex-update")) v.scheme = kSchemes.at(a.vertex_update);
  if (st.given("--vertex-iterations")) v.iterations = a.vertex_iterations;
  if (st.given("--vertex-fidelity")) {
    if (v.scheme != VertexUpdateScheme::Zhang2018)
      throw UsageError("--vertex-fidelity applies only to --vertex-update zhang");
    v.fidelity = a.vertex_fidelity;
  }
  return v;
}

MethodOptions build_options(const State& st) {
  const Args& a = st.args;
  for (const auto& s : st.specific) {
    if (s.option->count() == 0) continue;
    if (std::find(s.methods.begin(), s.methods.end(), a.method) == s.methods.end())
      throw UsageError(s.option->get_name() + " does not apply to --method " + a.method +
                       " (it applies to: " + join(s.methods) + ")");
  }
  if (st.given("--iterations") && st.given("--normal-iterations"))
    throw UsageError("give only one of --iterations and --normal-iterations");

  if (a.method == "aso") {
    AsoOptions o = AsoOptions::preset(a.preset);
    if (st.given("--alpha")) o.alpha = a.alpha;
    if (st.given("--sigma")) o.sigma = a.sigma;
    if (st.given("--penalty")) o.penalty = a.penalty;
    if (st.given("--tolerance")) o.tolerance = a.tolerance;
    if (st.given("--iterations")) o.max_iterations = a.iterations;
    if (a.fixed_weights) o.dynamic_weights = false;
    if (a.isotropic) o.anisotropic = false;
    if (st.given("--operator")) o.regularizer = kOperators.at(a.op);
    if (st.given("--solver")) o.solver = kSolvers.at(a.solver);
    o.vertex = vertex_options(st, o.vertex);
    return o;
  }
  if (a.method == "tv") {
    TvOptions o;
    if (st.given("--alpha")) o.alpha = a.alpha;
    if (st.given("--penalty")) o.penalty = a.penalty;
    if (st.given("--tolerance")) o.tolerance = a.tolerance;
    if (st.given("--iterations")) o.max_iterations = a.iterations;
    if (st.given("--solver")) o.solver = kSolvers.at(a.solver);
    o.vertex = vertex_options(st, o.vertex);
    return o;
  }
  if (a.method == "bnf-local") {
    BnfLocalOptions o;
    if (st.given("--sigma-s")) o.sigma_s = a.sigma_s;
    if (st.given("--sigma-c")) o.sigma_c = a.sigma_c;
    if (st.given("--iterations")) o.normal_iterations = a.iterations;
    if (st.given("--normal-iterations")) o.normal_iterations = a.normal_iterations;
    o.vertex = vertex_options(st, o.vertex);
    return o;
  }
  if (a.method == "bnf-global") {
    BnfGlobalOptions o;
    if (st.given("--lambda")) o.lambda = a.lambda;
    if (st.given("--sigma-s")) o.sigma_s = a.sigma_s;
    if (st.given("--sigma-c")) o.sigma_c = a.sigma_c;
    o.vertex = vertex_options(st, o.vertex);
    return o;
  }
  if (a.method == "l0") {
    L0Options o;
    if (st.given("--lambda")) o.lambda = a.lambda;
    if (st.given("--beta-min")) o.beta_min = a.beta_min;
    if (st.given("--beta-max")) o.beta_max = a.beta_max;
    if (st.given("--beta-rate")) o.beta_rate = a.beta_rate;
    if (st.given("--regularizer")) o.regularizer = a.regularizer;
    if (a.fixed_operator) o.update_operator = false;
    return o;
  }
  if (a.method == "rhm") {
    RhmOptions o;
    if (st.given("--iterations")) o.iterations = a.iterations;
    if (st.given("--radius")) o.radius = a.radius;
    if (st.given("--sigma-s")) o.sigma_s = a.sigma_s;
    if (st.given("--fairing")) o.fairing = a.fairing;
    if (st.given("--fairing-decay")) o.fairing_decay = a.fairing_decay;
    if (st.given("--vertex-iterations")) o.vertex_iterations = a.vertex_iterations;
    return o;
  }
  throw UsageError("--method: unknown method '" + a.method + "'");
}

}  // namespace

MainParameters main_parameters(const MethodOptions& options, const Vertices& V, const Faces& F) {
  MainParameters p;
  if (const auto* aso = std::get_if<AsoOptions>(&options)) {
    p.alpha = aso->alpha;
    p.sigma = aso->sigma;
    p.penalty = aso->penalty;
  } else if (const auto* tv = std::get_if<TvOptions>(&options)) {
    p.alpha = tv->alpha;
    p.penalty = tv->penalty;
  }
  if (p.alpha) p.alpha_bbox = alpha_bbox_equivalent(*p.alpha, V, F);
  return p;
}

Command register_denoise(CLI::App& parent) {
  auto st = std::make_shared<State>();
  CLI::App* sub = parent.add_subcommand(
      "denoise",
      "Denoise a mesh. Default: ASO with preset cad. Options that do not apply to the chosen "
      "method are an error; explicit options override the preset.");
  register_options(sub, *st);
  sub->footer(
      "Examples:\n"
      "  meshdenoise denoise noisy.obj -o clean.obj\n"
      "  meshdenoise denoise scan.ply -o out.ply --preset smooth --alpha 6\n"
      "  meshdenoise denoise noisy.off -o out.off --method bnf-local --sigma-s 0.3 --json\n"
      "alpha, sigma and the penalty are at unit mean edge length (scale and resolution\n"
      "independent); --json reports alpha_bbox, the paper's convention (unit bbox diagonal).");

  auto run = [st]() -> int {
    const Args& a = st->args;
    const MethodOptions options = build_options(*st);
    validate_as_usage([&] { std::visit([](const auto& o) { o.validate(); }, options); });
    check_output_extension(a.output);

    ReadReport report;
    const TriMesh mesh = read_mesh(a.input, &report);
    DenoiseResult result;
    {
      ProgressDisplay progress(!a.quiet && !a.json);
      result = denoise(mesh, options, progress.callback());
    }
    WriteOptions wo;
    wo.binary = a.binary;
    write_mesh(a.output, TriMesh{result.V, mesh.F}, wo);

    const MainParameters p = main_parameters(options, mesh.V, mesh.F);
    const bool is_aso = std::holds_alternative<AsoOptions>(options);
    if (a.json) {
      JsonObject j;
      j.add("method", std::string(method_name(options)));
      if (is_aso) j.add("preset", a.preset); else j.add_null("preset");
      j.add("input", a.input).add("output", a.output)
          .add("vertices", static_cast<int>(mesh.V.rows())).add("faces", static_cast<int>(mesh.F.rows()))
          .add("seconds", result.seconds).add("seconds_normals", result.seconds_normals)
          .add("seconds_vertices", result.seconds_vertices).add("iterations", result.iterations)
          .add("residual", result.residual).add("alpha", p.alpha).add("sigma", p.sigma)
          .add("penalty", p.penalty).add("alpha_bbox", p.alpha_bbox)
          .add("reoriented_faces", result.reoriented_faces)
          .add("non_orientable_components", result.non_orientable_components)
          .add("parameters", method_parameters_json(options));
      print_json(j);
    } else if (!a.quiet) {
      std::cout << "denoised " << a.input << " -> " << a.output << " with "
                << method_name(options) << (is_aso ? " (preset " + a.preset + ")" : "") << "\n";
      if (p.alpha) {
        std::cout << "  alpha " << fmt(*p.alpha) << " (paper convention, unit bbox diagonal: "
                  << fmt(*p.alpha_bbox) << ")";
        if (p.sigma) std::cout << ", sigma " << fmt(*p.sigma);
        if (p.penalty) std::cout << ", penalty " << fmt(*p.penalty);
        std::cout << "\n";
      }
      std::cout << "  " << mesh.V.rows() << " vertices, " << mesh.F.rows() << " faces; "
                << result.iterations << " iterations, residual " << fmt(result.residual) << "\n"
                << "  time " << fmt(result.seconds, 3) << " s (normals "
                << fmt(result.seconds_normals, 3) << " s, vertices "
                << fmt(result.seconds_vertices, 3) << " s), without I/O\n";
      if (result.reoriented_faces > 0 || result.non_orientable_components > 0)
        std::cout << "  " << result.reoriented_faces
                  << " faces processed with reversed winding for consistent orientation; "
                  << result.non_orientable_components << " non-orientable components\n";
      std::cout << std::flush;
    }
    return 0;
  };
  return {sub, run};
}

}  // namespace meshdenoise::cli
