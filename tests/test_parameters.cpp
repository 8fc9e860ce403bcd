// The parameter tables (meshdenoise/parameters.h, methods.h): the one description of every method
// parameter from which the CLI, the manifests, the JSON and validate() are derived.
#include <gtest/gtest.h>

#include <cctype>
#include <set>
#include <string>

#include "meshdenoise/errors.h"
#include "meshdenoise/methods.h"

namespace {

using namespace meshdenoise;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidParameterError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Parameters, NumbersAndRangesPrintExactly) {
  EXPECT_EQ(format_number(70), "70");
  EXPECT_EQ(format_number(100000), "100000");
  EXPECT_EQ(format_number(1e6), "1e6");
  EXPECT_EQ(format_number(1e8), "1e8");
  EXPECT_EQ(format_number(1e-5), "1e-5");
  EXPECT_EQ(format_number(0.001), "0.001");
  EXPECT_EQ(format_number(0.35), "0.35");
  EXPECT_EQ(format_number(-2.5), "-2.5");
  EXPECT_EQ(format_number(1.4142135623730951), "1.4142135623730951");
  EXPECT_EQ(open_closed(0, 1e8).text(), "(0, 1e8]");
  EXPECT_EQ(closed_open(0, 1).text(), "[0, 1)");
  EXPECT_TRUE(open_closed(0, 1).contains(1));
  EXPECT_FALSE(open_closed(0, 1).contains(0));
  EXPECT_FALSE(closed(0, 1).contains(std::nan("")));
  EXPECT_EQ(snake_name("vertex-fidelity"), "vertex_fidelity");
}

TEST(Parameters, TablesAreWellFormed) {
  std::map<std::string, ParameterKind> kinds;  // one kind per name across methods (one CLI option)
  for (const MethodInfo& m : methods()) {
    std::set<std::string> names;
    for (const ParameterInfo& p : m.parameters) {
      const std::string name(p.name);
      EXPECT_TRUE(names.insert(name).second) << m.name << " repeats " << name;
      for (char c : name) EXPECT_TRUE(std::islower(c) || std::isdigit(c) || c == '-') << name;
      EXPECT_FALSE(p.doc.empty()) << m.name << " " << name;
      const auto [it, fresh] = kinds.emplace(name, p.kind);
      EXPECT_EQ(it->second, p.kind) << name << " has two kinds";
      if (p.kind == ParameterKind::Choice) EXPECT_GE(p.choices.size(), 2u) << name;
      if (p.kind == ParameterKind::Real || p.kind == ParameterKind::Integer)
        EXPECT_LT(p.range.min, p.range.max) << name;
    }
    EXPECT_EQ(&method_info(m.name), &m);
    EXPECT_EQ(method_name(method_defaults(m.name)), m.name);
  }
  EXPECT_EQ(methods().size(), std::variant_size_v<MethodOptions>);
}

TEST(Parameters, DefaultsAndPresetsAreValidAndFlagsStartOff) {
  for (const MethodInfo& m : methods()) {
    std::vector<std::string> presets{""};
    for (const PresetInfo& p : m.presets) presets.emplace_back(p.name);
    for (const std::string& preset : presets) {
      const MethodOptions o = method_defaults(m.name, preset);
      EXPECT_NO_THROW(validate(o)) << m.name << " " << preset;
      for (const ParameterInfo& p : m.parameters) {
        const ParameterValue v = get_parameter(o, p.name);
        EXPECT_NO_THROW(check_parameter_value(p, v, m.name)) << m.name << " " << p.name;
        if (p.kind == ParameterKind::Flag) EXPECT_FALSE(std::get<bool>(v)) << m.name << " " << p.name;
      }
    }
  }
}

TEST(Parameters, StructDefaultsAreTheDocumentedDefaults) {
  // AsoOptions{} is preset cad, the documented default, field by field.
  const MethodOptions plain = AsoOptions{}, cad = AsoOptions::preset("cad");
  for (const ParameterInfo& p : method_info("aso").parameters)
    EXPECT_EQ(get_parameter(plain, p.name), get_parameter(cad, p.name)) << p.name;
  EXPECT_EQ(method_info("aso").presets.front().name, "cad");
  const AsoOptions smooth = AsoOptions::preset("smooth");
  EXPECT_EQ(smooth.alpha, 8.0);
  EXPECT_EQ(smooth.sigma, 3.0);
  EXPECT_EQ(smooth.penalty, 0.8);
}

TEST(Parameters, SetGetRoundTripEveryParameter) {
  for (const MethodInfo& m : methods())
    for (const ParameterInfo& p : m.parameters) {
      MethodOptions o = method_defaults(m.name);
      ParameterValue v;
      switch (p.kind) {
        case ParameterKind::Real: v = p.range.max_open ? (p.range.min + p.range.max) / 2 : p.range.max; break;
        case ParameterKind::Integer: v = p.range.max; break;
        case ParameterKind::Flag: v = true; break;
        case ParameterKind::Choice: v = std::string(p.choices.back()); break;
      }
      if (!std::isfinite(std::get_if<double>(&v) ? *std::get_if<double>(&v) : 0.0)) v = 12.5;
      if (m.name == "l0" && (p.name == "beta-min" || p.name == "beta-max" || p.name == "beta-rate"))
        continue;  // cross-field constraints: covered below
      set_parameter(o, p.name, v);
      EXPECT_EQ(get_parameter(o, p.name), v) << m.name << " " << p.name;
      MethodOptions t = method_defaults(m.name);
      set_parameter_text(t, p.name, format_value(v));
      EXPECT_EQ(get_parameter(t, p.name), v) << m.name << " " << p.name << " from text";
    }
}

TEST(Parameters, ErrorsNameMethodParameterAndRange) {
  MethodOptions o = method_defaults("aso");
  EXPECT_EQ(error_of([&] { set_parameter(o, "alpha", -1.0); }),
            "aso: alpha = -1 is out of range (0, 1e8]");
  EXPECT_EQ(error_of([&] { set_parameter_text(o, "iterations", "2.5"); }),
            "aso: iterations = 2.5 is not an integer");
  EXPECT_EQ(error_of([&] { set_parameter_text(o, "alpha", "4x"); }), "aso: alpha = '4x' is not a number");
  EXPECT_EQ(error_of([&] { set_parameter_text(o, "fixed-weights", "maybe"); }),
            "aso: fixed-weights = 'maybe' is not true or false");
  EXPECT_EQ(error_of([&] { set_parameter(o, "operator", std::string("cubic")); }),
            "aso: operator = 'cubic' is not second-order, gradient or laplace");
  EXPECT_EQ(error_of([&] { set_parameter(o, "alpha", true); }), "aso: alpha takes a number, got true");
  EXPECT_EQ(error_of([&] { get_parameter(o, "lambda"); }).rfind("method aso has no parameter 'lambda' (it has: alpha, sigma,", 0), 0u);
  EXPECT_EQ(error_of([&] { method_defaults("nosuch"); }),
            "unknown method 'nosuch' (expected aso, bnf-local, bnf-global, tv, l0, rhm)");
  EXPECT_EQ(error_of([&] { method_defaults("tv", "cad"); }), "tv: unknown preset 'cad' (it has none)");
  // A failed set leaves the options unchanged.
  EXPECT_EQ(std::get<AsoOptions>(o).alpha, 4.0);
  // Direct field writes are caught by validate() with the same wording.
  AsoOptions a;
  a.sigma = 0;
  EXPECT_EQ(error_of([&] { a.validate(); }), "aso: sigma = 0 is out of range (0, 1000]");
  L0Options l;
  l.beta_min = 2e3;
  EXPECT_EQ(error_of([&] { l.validate(); }), "l0: beta-min = 2000 must be below beta-max = 1000");
}

TEST(Parameters, NestedAndConditionalParameters) {
  MethodOptions o = method_defaults("bnf-local");
  EXPECT_EQ(std::get<std::string>(get_parameter(o, "vertex-update")), "sun");
  EXPECT_FALSE(parameter_applies(o, "vertex-fidelity"));
  set_parameter_text(o, "vertex-update", "zhang");
  set_parameter_text(o, "vertex-iterations", "7");
  const auto& b = std::get<BnfLocalOptions>(o);
  EXPECT_EQ(b.vertex.scheme, VertexUpdateScheme::Zhang2018);
  EXPECT_EQ(b.vertex.iterations, 7);
  EXPECT_TRUE(parameter_applies(o, "vertex-fidelity"));
  MethodOptions l0 = method_defaults("l0");
  EXPECT_TRUE(parameter_applies(l0, "cg-tolerance"));
  set_parameter_text(l0, "solver", "cholesky");
  EXPECT_EQ(std::get<L0Options>(l0).solver, LinearSolver::Cholesky);
  EXPECT_FALSE(parameter_applies(l0, "cg-tolerance"));
  // TV shares ASO's descriptions of the fields they have in common.
  EXPECT_EQ(find_parameter(method_info("tv"), "alpha")->doc, find_parameter(method_info("aso"), "alpha")->doc);
}

}  // namespace
