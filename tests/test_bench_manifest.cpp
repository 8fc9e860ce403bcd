// The benchmark harness as a library (meshdenoise_bench, no CLI): manifest parsing (directives
// and defaults, grid expansion, includes, errors naming file and line), mesh_base_name,
// build_method's mapping of key=value onto options, aggregate() over seeds, and a tiny run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "meshdenoise/errors.h"
#include "meshdenoise_bench/bench.h"
#include "meshdenoise_tools/common.h"

namespace fs = std::filesystem;
namespace bench = meshdenoise::tools::bench;
using bench::Dim;
using meshdenoise::tools::UsageError;

namespace {

// Each test gets an empty folder for its manifests, removed afterwards unless the test failed.
class Harness : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("meshdenoise-harness-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  // Writes dir/name (creating folders) and returns its path as the parser will print it.
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }

  // what() of the UsageError that reading `text` as bad.txt throws.
  std::string error_of(const std::string& text) const {
    const std::string p = write("bad.txt", text);
    try {
      bench::read_manifest(p);
    } catch (const UsageError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return "";
  }
  std::string bad() const { return "manifest '" + (dir_ / "bad.txt").string() + "'"; }

  fs::path dir_;
};

std::vector<std::string> labels(const bench::Experiment& e) {
  std::vector<std::string> out;
  for (const auto& m : e.methods) out.push_back(m.label);
  return out;
}

TEST_F(Harness, DirectivesAndDefaults) {
  const std::string path = write("m.txt", R"(# a comment line
title My bench
cad cube block
smooth bunny
max-error 15
method A aso preset=kind   # trailing comment
method B bnf-local sigma-s=0.3

experiment first
title First table
note one
note two
meshes shape:cube:4 block
levels 0.1 0.3
directions normal random
seeds 1 2 3
methods B A
rows mesh level
columns method direction
sheets yes
paper block A 1.5 2.5 3.5
quick meshes block
quick seeds 2

experiment second
meshes shape:icosphere:1
method C tv
)");
  const bench::Manifest m = bench::read_manifest(path);
  EXPECT_EQ(m.path, path);
  EXPECT_EQ(m.title, "My bench");
  EXPECT_EQ(m.kind, (std::map<std::string, std::string>{{"block", "cad"}, {"bunny", "smooth"}, {"cube", "cad"}}));
  EXPECT_EQ(m.max_error_deg, 15);
  EXPECT_EQ(m.expected, "");
  ASSERT_EQ(m.experiments.size(), 2u);

  const bench::Experiment& a = m.experiments[0];
  EXPECT_EQ(a.name, "first");
  EXPECT_EQ(a.title, "First table");
  EXPECT_EQ(a.note, "one two");
  EXPECT_FALSE(a.tune);
  EXPECT_EQ(a.meshes, (std::vector<std::string>{"shape:cube:4", "block"}));
  EXPECT_EQ(a.levels, (std::vector<double>{0.1, 0.3}));
  EXPECT_EQ(a.directions, (std::vector<std::string>{"normal", "random"}));
  EXPECT_EQ(a.seeds, (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(labels(a), (std::vector<std::string>{"B", "A"}));
  EXPECT_EQ(a.methods[0].method, "bnf-local");
  EXPECT_EQ(a.methods[0].params, (bench::Params{{"sigma-s", "0.3"}}));
  EXPECT_EQ(a.methods[1].params, (bench::Params{{"preset", "kind"}}));
  EXPECT_EQ(a.rows, (std::vector<Dim>{Dim::Mesh, Dim::Level}));
  EXPECT_EQ(a.columns, (std::vector<Dim>{Dim::Method, Dim::Direction}));
  EXPECT_TRUE(a.sheets);
  ASSERT_EQ(a.paper.size(), 1u);
  const bench::PaperValue& p = a.paper.at({"block", "A"});
  EXPECT_EQ(p.msae, 1.5);
  EXPECT_EQ(p.ev2, 2.5);
  EXPECT_EQ(p.seconds, 3.5);
  EXPECT_TRUE(a.has_quick);
  EXPECT_EQ(a.quick_meshes, (std::vector<std::string>{"block"}));
  EXPECT_FALSE(a.quick_levels.has_value());
  EXPECT_EQ(a.quick_seeds, (std::vector<std::uint64_t>{2}));

  // Defaults of an experiment that sets only meshes and a method.
  const bench::Experiment& b = m.experiments[1];
  EXPECT_EQ(b.title, "second");
  EXPECT_EQ(b.note, "");
  EXPECT_EQ(b.levels, (std::vector<double>{0.2}));
  EXPECT_EQ(b.directions, (std::vector<std::string>{"normal"}));
  EXPECT_EQ(b.seeds, (std::vector<std::uint64_t>{1}));
  EXPECT_EQ(b.rows, (std::vector<Dim>{Dim::Mesh}));
  EXPECT_EQ(b.columns, (std::vector<Dim>{Dim::Method}));
  EXPECT_FALSE(b.sheets);
  EXPECT_FALSE(b.has_quick);
  EXPECT_EQ(labels(b), (std::vector<std::string>{"C"}));
}

// Comma-separated values: one method per combination, first key varying slowest, labelled by the
// grid values; tune experiments also keep the line's base (its single-valued parameters only).
TEST_F(Harness, GridIsTheCartesianProductWithAnImplicitBaseForTune) {
  const std::string grid = "method ASO aso iterations=5 alpha=2,8 sigma=0.4,0.6,0.8\n";
  const bench::Manifest m = bench::read_manifest(write("m.txt",
      "experiment tuned\nkind tune\nmeshes shape:cube:4\n" + grid + "method TV tv alpha=1\n"
      "experiment table\nmeshes shape:cube:4\n" + grid));
  ASSERT_EQ(m.experiments.size(), 2u);
  const std::vector<std::string> points = {
      "ASO alpha=2 sigma=0.4", "ASO alpha=2 sigma=0.6", "ASO alpha=2 sigma=0.8",
      "ASO alpha=8 sigma=0.4", "ASO alpha=8 sigma=0.6", "ASO alpha=8 sigma=0.8"};

  const bench::Experiment& tune = m.experiments[0];
  EXPECT_TRUE(tune.tune);
  std::vector<std::string> expected = {"ASO"};
  expected.insert(expected.end(), points.begin(), points.end());
  expected.push_back("TV");
  ASSERT_EQ(labels(tune), expected);
  const bench::MethodSpec& base = tune.methods[0];
  EXPECT_TRUE(base.implicit_base);
  EXPECT_EQ(base.group, "ASO");
  EXPECT_EQ(base.method, "aso");
  EXPECT_EQ(base.grid, "");
  EXPECT_EQ(base.params, (bench::Params{{"iterations", "5"}}));
  const bench::MethodSpec& first = tune.methods[1];
  EXPECT_FALSE(first.implicit_base);
  EXPECT_EQ(first.group, "ASO");
  EXPECT_EQ(first.grid, "alpha=2 sigma=0.4");
  EXPECT_EQ(first.params, (bench::Params{{"iterations", "5"}, {"alpha", "2"}, {"sigma", "0.4"}}));
  EXPECT_EQ(tune.methods[6].params,
            (bench::Params{{"iterations", "5"}, {"alpha", "8"}, {"sigma", "0.8"}}));
  for (int i = 1; i <= 6; ++i) EXPECT_EQ(tune.methods[i].group, "ASO");
  // A line without a grid is one method, not a base plus points.
  EXPECT_FALSE(tune.methods[7].implicit_base);
  EXPECT_EQ(tune.methods[7].grid, "");
  EXPECT_EQ(tune.methods[7].group, "TV");

  // Table experiments drop the implicit base.
  EXPECT_EQ(labels(m.experiments[1]), points);
}

TEST_F(Harness, IncludesAreRelativeToTheIncludingFile) {
  write("parts/common.txt",
        "cad cube\n"
        "include more/methods.txt\n"
        "expected ../tolerances.tsv\n"
        "view cube up=z az=10 el=5 detail=0.1,0.2,0.3 zoom=2\n");
  write("parts/more/methods.txt", "method T tv alpha=3\n");
  const bench::Manifest m = bench::read_manifest(
      write("main.txt", "include parts/common.txt\nexperiment a\nmeshes shape:cube:4\nmethods T\n"));
  EXPECT_EQ(m.kind.at("cube"), "cad");
  // `expected` is relative to the file that names it (parts/), not to main.txt.
  EXPECT_EQ(fs::path(m.expected).lexically_normal(), (dir_ / "tolerances.tsv").lexically_normal());
  ASSERT_EQ(m.experiments.size(), 1u);
  ASSERT_EQ(m.experiments[0].methods.size(), 1u);
  EXPECT_EQ(m.experiments[0].methods[0].method, "tv");
  EXPECT_EQ(m.experiments[0].methods[0].params, (bench::Params{{"alpha", "3"}}));

  const bench::SheetView& v = m.views.at("cube");
  EXPECT_EQ(v.full.azimuth, 10);
  EXPECT_EQ(v.full.elevation, 5);
  EXPECT_EQ(v.full.up, "z");
  EXPECT_EQ(v.full.zoom, 1);
  EXPECT_FALSE(v.full.center.has_value());
  EXPECT_EQ(v.detail.azimuth, 10);
  EXPECT_EQ(v.detail.elevation, 5);
  EXPECT_EQ(v.detail.up, "z");
  EXPECT_EQ(v.detail.zoom, 2);
  EXPECT_EQ(v.detail.center, (std::array<double, 3>{0.1, 0.2, 0.3}));

  // Errors inside an included file name that file and its own line number.
  write("parts/more/methods.txt", "# methods\nmethod T tv alpah=3\n");
  try {
    bench::read_manifest((dir_ / "main.txt").string());
    ADD_FAILURE() << "no error";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("manifest '" + (dir_ / "parts/more/methods.txt").string() +
                                         "' line 2: method tv has no parameter 'alpah'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(error_of("include parts/nothere.txt\n"),
            "manifest '" + (dir_ / "parts/nothere.txt").string() + "': cannot open it");
  write("loop.txt", "include loop.txt\n");
  EXPECT_NE(error_of("include loop.txt\n").find("includes nest too deep"), std::string::npos);
}

TEST_F(Harness, ErrorsNameFileLineAndProblem) {
  const std::string exp = "experiment a\nmeshes shape:cube:4\n";  // lines 1-2
  struct Case {
    std::string text, message;
  };
  const std::vector<Case> cases = {
      {"bogus 1\n", bad() + " line 1: unknown directive 'bogus' before the first experiment"},
      {exp + "wibble\n", bad() + " line 3: unknown directive 'wibble' in an experiment"},
      {exp + "method X aso alpah=3\n",
       bad() + " line 3: method aso has no parameter 'alpah' (it has: alpha, sigma,"},
      {exp + "method X rhm alpha=3\n",
       bad() + " line 3: method rhm has no parameter 'alpha' (it has: iterations, radius, "
               "sigma-s, fairing, fairing-decay, vertex-iterations, unfold)"},
      {exp + "method X aso fixed-weights=heavy\n",
       bad() + " line 3: aso: fixed-weights = 'heavy' is not true or false"},
      {exp + "method X aso operator=cubic\n",
       bad() + " line 3: aso: operator = 'cubic' is not second-order, gradient or laplace"},
      {exp + "method X tv alpha=abc\n", bad() + " line 3: tv: alpha = 'abc' is not a number"},
      {exp + "method X tv iterations=2.5\n", bad() + " line 3: tv: iterations = 2.5 is not an integer"},
      {exp + "method X tv alpha\n", bad() + " line 3: parameter 'alpha' is not key=value"},
      {exp + "method X aso preset=sharp\n", bad() + " line 3: preset 'sharp' is not cad, smooth or kind"},
      {exp + "methods ASO\n", bad() + " line 3: no global method labelled 'ASO'"},
      {exp + "seeds x\n", bad() + " line 3: seeds: 'x' is not a number"},
      {exp + "directions sideways\n", bad() + " line 3: direction 'sideways' is not normal or random"},
      {exp + "rows mesh diagonal\n",
       bad() + " line 3: rows: 'diagonal' is not one of mesh, level, direction, method"},
      {exp + "kind best\n", bad() + " line 3: kind is table or tune"},
      {"view cube tilt=3\n", bad() + " line 1: view key 'tilt' is not az, el, up, detail or zoom"},
      {"view cube el=100\n", bad() + " line 1: elevation 100 is outside [-90, 90]"},
      {"method A tv\nmethod A tv alpha=2\n", bad() + " line 2: method label 'A' repeats"},
      {exp + "method T tv\nexperiment a\n", bad() + " line 4: experiment 'a' repeats"},
      // Label clashes are found per experiment once every line is read.
      {exp + "method T tv\nmethod T tv alpha=2\n", bad() + " experiment a: method label 'T' repeats"},
      {exp + "method T tv alpha=1,2\nmethod T tv alpha=2,3\n",
       bad() + " experiment a: method label 'T alpha=2' repeats"},
      {exp + "method T tv\nrows method\ncolumns method\n",
       bad() + " experiment a: a dimension is both a row and a column"},
      {"experiment a\nmethod T tv\n", bad() + " experiment a: no meshes"},
      {exp, bad() + " experiment a: no methods"},
      {"cad cube\n", bad() + ": no experiment"},
  };
  for (const Case& c : cases) {
    const std::string what = error_of(c.text);
    EXPECT_EQ(what.substr(0, c.message.size()), c.message) << c.text;
  }
  // The library's own range check, with the manifest line in front.
  EXPECT_EQ(error_of(exp + "method X aso alpha=-1\n").rfind(bad() + " line 3: ", 0), 0u);
  // A tools::UsageError is a meshdenoise::Error.
  write("bad.txt", "bogus\n");
  EXPECT_THROW(bench::read_manifest((dir_ / "bad.txt").string()), meshdenoise::Error);
  EXPECT_THROW(bench::read_manifest((dir_ / "absent.txt").string()), UsageError);
}

TEST(MeshBaseName, StripsFoldersLevelsAndShapeParameters) {
  EXPECT_EQ(bench::mesh_base_name("block"), "block");
  EXPECT_EQ(bench::mesh_base_name("pairs/block-0.4"), "block");
  EXPECT_EQ(bench::mesh_base_name("pairs/fandisk-0.3"), "fandisk");
  EXPECT_EQ(bench::mesh_base_name("pairs/cad-part-0.1"), "cad-part");
  EXPECT_EQ(bench::mesh_base_name("pairs/nolevel"), "nolevel");
  EXPECT_EQ(bench::mesh_base_name("shape:cube:8"), "cube");
  EXPECT_EQ(bench::mesh_base_name("shape:icosphere"), "icosphere");
}

bench::MethodSpec spec(const std::string& method, bench::Params params) {
  bench::MethodSpec s;
  s.label = s.group = method;
  s.method = method;
  s.params = std::move(params);
  return s;
}

// What the manifests rely on: preset=kind by mesh kind, explicit keys over the preset, shared
// vertex-* keys, booleans; errors carry the given context.
TEST(BuildMethod, MapsKeysOntoTheOptionsStructs) {
  using namespace meshdenoise;
  const AsoOptions cad = AsoOptions::preset("cad"), smooth = AsoOptions::preset("smooth");
  auto aso = [](const MethodOptions& o) { return std::get<AsoOptions>(o); };

  AsoOptions o = aso(bench::build_method(spec("aso", {{"preset", "kind"}}), "smooth", "ctx"));
  EXPECT_EQ(o.alpha, smooth.alpha);
  EXPECT_EQ(o.sigma, smooth.sigma);
  o = aso(bench::build_method(spec("aso", {}), "cad", "ctx"));
  EXPECT_EQ(o.alpha, cad.alpha);
  EXPECT_EQ(o.sigma, cad.sigma);
  o = aso(bench::build_method(spec("aso", {{"preset", "smooth"}, {"alpha", "5"}}), "cad", "ctx"));
  EXPECT_EQ(o.sigma, smooth.sigma);
  EXPECT_EQ(o.alpha, 5);
  o = aso(bench::build_method(
      spec("aso", {{"fixed-weights", "true"}, {"isotropic", "yes"}, {"operator", "laplace"},
                   {"solver", "cholesky"}, {"iterations", "7"}}),
      "cad", "ctx"));
  EXPECT_TRUE(o.fixed_weights);
  EXPECT_TRUE(o.isotropic);
  EXPECT_EQ(o.regularizer, RegularizerOperator::Laplace);
  EXPECT_EQ(o.solver, LinearSolver::Cholesky);
  EXPECT_EQ(o.iterations, 7);

  const TvOptions tv = std::get<TvOptions>(bench::build_method(
      spec("tv", {{"vertex-update", "sun"}, {"vertex-iterations", "9"}}), "cad", "ctx"));
  EXPECT_EQ(tv.vertex.scheme, VertexUpdateScheme::Sun2007);
  EXPECT_EQ(tv.vertex.iterations, 9);
  const L0Options l0 =
      std::get<L0Options>(bench::build_method(spec("l0", {{"fixed-operator", "yes"}}), "cad", "ctx"));
  EXPECT_TRUE(l0.fixed_operator);
  const BnfLocalOptions bnf = std::get<BnfLocalOptions>(
      bench::build_method(spec("bnf-local", {{"iterations", "4"}}), "smooth", "ctx"));
  EXPECT_EQ(bnf.iterations, 4);

  try {
    bench::build_method(spec("rhm", {{"alpha", "1"}}), "cad", "experiment x method y");
    ADD_FAILURE() << "no error";
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()),
              "experiment x method y: method rhm has no parameter 'alpha' (it has: iterations, "
              "radius, sigma-s, fairing, fairing-decay, vertex-iterations, unfold)");
  }
  EXPECT_THROW(bench::build_method(spec("nosuch", {}), "cad", "ctx"), UsageError);
}

// A mesh shared by the hand-built cases: 4 vertices, 4 faces.
std::shared_ptr<const meshdenoise::TriMesh> tetrahedron() {
  meshdenoise::TriMesh t;
  t.V.resize(4, 3);
  t.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  t.F.resize(4, 3);
  t.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return std::make_shared<const meshdenoise::TriMesh>(t);
}

TEST(Aggregate, MeanAndSampleSdOverSeedsAndCollectsErrors) {
  bench::Manifest man;
  bench::Experiment e;
  e.name = "x";
  e.methods = {spec("tv", {}), spec("bnf-local", {})};
  man.experiments = {e};
  bench::Results res;
  res.manifest = &man;
  res.effective = {e};
  res.experiments = {0};
  const auto mesh = tetrahedron();
  for (std::uint64_t seed : {1, 2, 3}) {
    bench::Case c;
    c.mesh = "tet";
    c.level = 0.2;
    c.direction = "normal";
    c.seed = seed;
    c.clean = c.noisy = mesh;
    res.cases.push_back(c);
  }
  bench::Case pub;
  pub.mesh = "pairs/tet-0.1";
  pub.published = true;
  pub.direction = "published";
  pub.clean = pub.noisy = mesh;
  res.cases.push_back(pub);

  auto run = [&](int case_index, int method, double msae) {
    bench::Run r;
    r.case_index = case_index;
    r.method = method;
    r.done = true;
    r.msae = msae;
    r.ev2_bbox = 0.5 + case_index;
    r.seconds = 2;
    r.flipped = case_index;
    res.runs.push_back(r);
    return &res.runs.back();
  };
  run(0, 0, 1);
  run(0, 1, 0)->error = "boom";
  run(1, 0, 2);
  run(1, 1, 4);
  run(2, 0, 6);
  run(2, 1, 8);
  run(3, 0, 0.25);

  const std::vector<bench::Aggregate> aggs = bench::aggregate(res);
  ASSERT_EQ(aggs.size(), 3u);  // in order of first appearance
  const bench::Aggregate& a = aggs[0];
  EXPECT_EQ(a.experiment, 0);
  EXPECT_EQ(a.method, 0);
  EXPECT_EQ(a.mesh, "tet");
  EXPECT_FALSE(a.published);
  EXPECT_EQ(a.level, 0.2);
  EXPECT_EQ(a.direction, "normal");
  EXPECT_EQ(a.vertices, 4);
  EXPECT_EQ(a.faces, 4);
  EXPECT_EQ(a.seeds, (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_TRUE(a.errors.empty());
  EXPECT_EQ(a.msae.n, 3);
  EXPECT_EQ(a.msae.mean, 3);             // (1 + 2 + 6) / 3
  EXPECT_EQ(a.msae.sd, std::sqrt(7.0));  // (4 + 1 + 9) / (3 - 1)
  EXPECT_EQ(a.ev2_bbox.mean, 1.5);       // 0.5, 1.5, 2.5
  EXPECT_EQ(a.ev2_bbox.sd, 1);
  EXPECT_EQ(a.flipped.mean, 1);
  EXPECT_EQ(a.flipped.sd, 1);
  EXPECT_EQ(a.seconds.mean, 2);
  EXPECT_EQ(a.seconds.sd, 0);

  // A failed run counts among the seeds, not in the statistics.
  const bench::Aggregate& b = aggs[1];
  EXPECT_EQ(b.method, 1);
  EXPECT_EQ(b.seeds, (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(b.errors, (std::vector<std::string>{"boom"}));
  EXPECT_EQ(b.msae.n, 2);
  EXPECT_EQ(b.msae.mean, 6);
  EXPECT_EQ(b.msae.sd, std::sqrt(8.0));  // (4 + 4) / (2 - 1)

  // One run: sd 0.
  const bench::Aggregate& c = aggs[2];
  EXPECT_TRUE(c.published);
  EXPECT_EQ(c.mesh, "pairs/tet-0.1");
  EXPECT_EQ(c.direction, "published");
  EXPECT_EQ(c.seeds, (std::vector<std::uint64_t>{0}));
  EXPECT_EQ(c.msae.n, 1);
  EXPECT_EQ(c.msae.mean, 0.25);
  EXPECT_EQ(c.msae.sd, 0);
}

// A real run on a generated shape (no data folder): runs, the --quick subset, reproducible numbers
// and the tolerance file round trip.
TEST_F(Harness, RunsAndChecksATinyManifest) {
  const bench::Manifest m = bench::read_manifest(write("m.txt",
      "experiment a\nmeshes shape:cube:4\nseeds 1 2\nmethod B bnf-local iterations=2\n"
      "quick seeds 2\n"
      "experiment b\nmeshes shape:icosphere:1\nmethod B bnf-local\n"));
  bench::RunSettings s;
  s.progress = false;
  s.sheets = false;
  const bench::Results r = bench::run_benchmark(m, s);
  EXPECT_EQ(r.experiments, (std::vector<int>{0, 1}));
  ASSERT_EQ(r.runs.size(), 3u);
  EXPECT_EQ(r.cases.size(), 3u);
  for (const auto& run : r.runs) {
    EXPECT_TRUE(run.done);
    EXPECT_EQ(run.error, "");
    EXPECT_GT(run.msae, 0);
    EXPECT_EQ(run.V.rows(), 0) << "results are kept only for sheets";
  }
  EXPECT_EQ(r.cases[0].kind, "cad");
  EXPECT_EQ(r.cases[2].kind, "smooth");  // icosphere without a kind line
  EXPECT_EQ(bench::aggregate(r).size(), 2u);

  const bench::Results again = bench::run_benchmark(m, s);
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    EXPECT_EQ(again.runs[i].msae, r.runs[i].msae);
    EXPECT_EQ(again.runs[i].ev2_bbox, r.runs[i].ev2_bbox);
  }

  s.quick = true;  // only experiment a has a quick subset: seed 2
  const bench::Results quick = bench::run_benchmark(m, s);
  EXPECT_EQ(quick.experiments, (std::vector<int>{0}));
  ASSERT_EQ(quick.runs.size(), 1u);
  EXPECT_EQ(quick.cases[0].seed, 2u);
  EXPECT_EQ(quick.runs[0].msae, r.runs[1].msae);

  const std::string tsv = (dir_ / "expected.tsv").string();
  bench::write_expected(quick, tsv, 0.01, "test");
  testing::internal::CaptureStdout();
  EXPECT_EQ(bench::check_expected(quick, tsv), 0);
  EXPECT_NE(testing::internal::GetCapturedStdout().find("2 values, 0 outside"), std::string::npos);

  s.quick = false;
  s.only = {"nosuch"};
  try {
    bench::run_benchmark(m, s);
    ADD_FAILURE() << "no error";
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()), "--only: manifest '" + m.path + "' has no experiment 'nosuch'");
  }
}

}  // namespace
