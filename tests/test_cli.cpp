// End-to-end tests of the meshdenoise command-line tool: runs the built binary
// (MESHDENOISE_CLI_PATH) on small meshes in a temporary folder and checks exit codes, JSON output
// (parsed by the minimal parser below), files written and error messages.
#include <gtest/gtest.h>

#include "meshdenoise/methods.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "meshdenoise/aso.h"
#include "meshdenoise/choose_options.h"
#include "meshdenoise/estimate.h"
#include "meshdenoise/io.h"
#include "meshdenoise/shapes.h"

#include "cli_support.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace meshdenoise::test;

namespace {

// ------------------------------------------------------------------ minimal JSON (RFC 8259) parser

struct Json {
  enum Type { Null, Bool, Number, String, Array, Object } type = Null;
  bool boolean = false;
  double number = 0;
  std::string string;
  std::vector<Json> array;
  std::map<std::string, Json> object;

  bool has(const std::string& key) const { return type == Object && object.count(key) > 0; }
  const Json& operator[](const std::string& key) const { return object.at(key); }
};

class JsonParser {
 public:
  explicit JsonParser(const std::string& text) : s_(text) {}
  // The whole text must be exactly one value (surrounded by whitespace).
  std::optional<Json> parse_document() {
    Json value;
    skip_ws();
    if (!parse_value(value)) return std::nullopt;
    skip_ws();
    if (i_ != s_.size()) return std::nullopt;
    return value;
  }

 private:
  void skip_ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r'))
      ++i_;
  }
  bool literal(const char* word) {
    const std::string w(word);
    if (s_.compare(i_, w.size(), w) != 0) return false;
    i_ += w.size();
    return true;
  }
  bool digits() {
    const std::size_t start = i_;
    while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    return i_ > start;
  }
  bool parse_number(Json& out) {
    const std::size_t start = i_;
    if (i_ < s_.size() && s_[i_] == '-') ++i_;
    if (i_ < s_.size() && s_[i_] == '0') {
      ++i_;
    } else if (!digits()) {
      return false;
    }
    if (i_ < s_.size() && s_[i_] == '.') {
      ++i_;
      if (!digits()) return false;
    }
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      ++i_;
      if (i_ < s_.size() && (s_[i_] == '+' || s_[i_] == '-')) ++i_;
      if (!digits()) return false;
    }
    out.type = Json::Number;
    out.number = std::strtod(s_.substr(start, i_ - start).c_str(), nullptr);
    return std::isfinite(out.number);
  }
  bool parse_string(std::string& out) {
    if (i_ >= s_.size() || s_[i_] != '"') return false;
    ++i_;
    while (i_ < s_.size()) {
      const char c = s_[i_++];
      if (c == '"') return true;
      if (static_cast<unsigned char>(c) < 0x20) return false;
      if (c != '\\') {
        out += c;
        continue;
      }
      if (i_ >= s_.size()) return false;
      const char e = s_[i_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u':
          for (int k = 0; k < 4; ++k, ++i_)
            if (i_ >= s_.size() || !std::isxdigit(static_cast<unsigned char>(s_[i_]))) return false;
          out += '?';
          break;
        default: return false;
      }
    }
    return false;
  }
  bool parse_value(Json& out) {
    if (i_ >= s_.size()) return false;
    const char c = s_[i_];
    if (c == '{') {
      ++i_;
      out.type = Json::Object;
      skip_ws();
      if (i_ < s_.size() && s_[i_] == '}') return ++i_, true;
      while (true) {
        skip_ws();
        std::string key;
        if (!parse_string(key) || out.object.count(key)) return false;  // no duplicate keys
        skip_ws();
        if (i_ >= s_.size() || s_[i_++] != ':') return false;
        skip_ws();
        if (!parse_value(out.object[key])) return false;
        skip_ws();
        if (i_ < s_.size() && s_[i_] == ',') { ++i_; continue; }
        if (i_ < s_.size() && s_[i_] == '}') return ++i_, true;
        return false;
      }
    }
    if (c == '[') {
      ++i_;
      out.type = Json::Array;
      skip_ws();
      if (i_ < s_.size() && s_[i_] == ']') return ++i_, true;
      while (true) {
        skip_ws();
        out.array.emplace_back();
        if (!parse_value(out.array.back())) return false;
        skip_ws();
        if (i_ < s_.size() && s_[i_] == ',') { ++i_; continue; }
        if (i_ < s_.size() && s_[i_] == ']') return ++i_, true;
        return false;
      }
    }
    if (c == '"') {
      out.type = Json::String;
      return parse_string(out.string);
    }
    if (literal("true")) { out.type = Json::Bool; out.boolean = true; return true; }
    if (literal("false")) { out.type = Json::Bool; out.boolean = false; return true; }
    if (literal("null")) { out.type = Json::Null; return true; }
    return parse_number(out);
  }

  const std::string& s_;
  std::size_t i_ = 0;
};

TEST(CliJsonParser, AcceptsValidRejectsInvalid) {
  auto ok = [](const std::string& t) { return JsonParser(t).parse_document().has_value(); };
  EXPECT_TRUE(ok(R"({"a": 1.5e-3, "b": [true, null, "x\"y\\u00e9"], "c": {}})"));
  EXPECT_TRUE(ok("  {}\n"));
  EXPECT_FALSE(ok("{} {}"));
  EXPECT_FALSE(ok(R"({"a": nan})"));
  EXPECT_FALSE(ok(R"({"a": 01})"));
  EXPECT_FALSE(ok(R"({"a": 1,})"));
  EXPECT_FALSE(ok(R"({"a": 1, "a": 2})"));
  EXPECT_FALSE(ok("{\"a\": \"tab\there\"}"));
}

// --------------------------------------------------------------------------------- helpers

// A closed cube [0, n]^3 of 12 n^2 triangles, outward winding: 6 n^2 + 2 vertices.
std::string cube_obj(int n) {
  std::map<std::array<int, 3>, int> index;
  std::vector<std::array<int, 3>> verts, tris;
  auto vid = [&](std::array<int, 3> p) {
    auto [it, inserted] = index.try_emplace(p, static_cast<int>(verts.size()));
    if (inserted) verts.push_back(p);
    return it->second;
  };
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;  // e_u x e_v = e_a
    for (int side : {0, n}) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          auto at = [&](int di, int dj) {
            std::array<int, 3> p{};
            p[a] = side;
            p[u] = i + di;
            p[v] = j + dj;
            return vid(p);
          };
          const int p00 = at(0, 0), p10 = at(1, 0), p11 = at(1, 1), p01 = at(0, 1);
          if (side == n) {
            tris.push_back({p00, p10, p11});
            tris.push_back({p00, p11, p01});
          } else {
            tris.push_back({p00, p11, p10});
            tris.push_back({p00, p01, p11});
          }
        }
      }
    }
  }
  std::ostringstream s;
  for (const auto& p : verts) s << "v " << p[0] << " " << p[1] << " " << p[2] << "\n";
  for (const auto& t : tris) s << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  return s.str();
}

class Cli : public meshdenoise::test::CliTest {
 protected:
  Cli() : CliTest("cli") {}

  // Runs with --json expected to succeed; returns the parsed object.
  Json run_json(const std::string& args) {
    const CliRun r = run(args);
    EXPECT_EQ(r.code, 0) << args << "\nstderr: " << r.err;
    EXPECT_EQ(r.err, "") << "--json must keep stderr quiet: " << args;
    auto json = JsonParser(r.out).parse_document();
    EXPECT_TRUE(json && json->type == Json::Object) << "not one JSON object: " << r.out;
    return json ? *json : Json{};
  }

  // A failure: exit in 1..125, one "meshdenoise: error:" message naming `needle`.
  void expect_error(const std::string& args, const std::string& needle, int code = 0) {
    const CliRun r = run(args);
    EXPECT_GE(r.code, 1) << args;
    EXPECT_LE(r.code, 125) << args;
    if (code) EXPECT_EQ(r.code, code) << args << "\nstderr: " << r.err;
    EXPECT_EQ(r.err.rfind("meshdenoise: error: ", 0), 0u) << args << "\nstderr: " << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\nstderr: " << r.err;
    EXPECT_EQ(r.out, "") << args;
  }

  // The clean cube and a noisy copy (0.3 x mean edge length along normals, seed 1).
  void make_cube_pair(int n = 6) {
    write_text(path("cube.obj"), cube_obj(n));
    const CliRun r = run("noise " + qpath("cube.obj") + " -o " + qpath("noisy.obj") + " --level 0.3");
    ASSERT_EQ(r.code, 0) << r.err;
  }
};

void expect_keys(const Json& j, const std::vector<std::string>& keys) {
  for (const auto& k : keys) EXPECT_TRUE(j.has(k)) << "missing JSON key " << k;
}

double num(const Json& j, const std::string& key) {
  if (!j.has(key) || j[key].type != Json::Number) {
    ADD_FAILURE() << "JSON key " << key << " is not a number";
    return std::nan("");
  }
  return j[key].number;
}

// ------------------------------------------------------------------------------------ tests

TEST_F(Cli, VersionAndTopLevelHelp) {
  CliRun r = run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("meshdenoise ", 0), 0u) << r.out;
  r = run("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* sub : {"denoise", "noise", "eval", "info", "demo"})
    EXPECT_NE(r.out.find(sub), std::string::npos) << sub;
}

TEST_F(Cli, EverySubcommandHelpShowsDefaults) {
  const std::map<std::string, std::vector<std::string>> expected = {
      {"denoise", {"--method", "=aso", "--preset", "=auto", "--alpha", "--sigma", "--penalty",
                   "--iterations", "--vertex-iterations", "--fixed-weights", "--operator",
                   "--vertex-update", "--lambda", "--sigma-s", "--sigma-c", "--solver", "--cg-tolerance",
                   "--json", "--quiet", "Default: aso cad"}},
      {"noise", {"--level", "--direction", "=normal", "--impulsive", "=1", "--seed"}},
      {"eval", {"--reference", "--json"}},
      {"info", {"--json"}},
      {"demo", {"meshdenoise-demo.obj", "--json", "--resolution"}}};
  for (const auto& [sub, needles] : expected) {
    const CliRun r = run(sub + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    for (const auto& n : needles) EXPECT_NE(r.out.find(n), std::string::npos) << sub << ": " << n;
  }
  // The documented defaults are the library's.
  const CliRun r = run("denoise --help");
  const auto cad = meshdenoise::AsoOptions::preset("cad");
  std::ostringstream alpha;
  alpha << "Default: aso cad " << cad.alpha;
  EXPECT_NE(r.out.find(alpha.str()), std::string::npos) << r.out;
}

TEST_F(Cli, NoiseIsSeededAndReportsItsParameters) {
  write_text(path("cube.obj"), cube_obj(4));
  const Json j = run_json("noise " + qpath("cube.obj") + " -o " + qpath("a.obj") +
                          " --level 0.3 --json");
  expect_keys(j, {"level", "seed", "direction", "fraction", "vertices", "faces", "output"});
  EXPECT_EQ(num(j, "level"), 0.3);
  EXPECT_EQ(num(j, "seed"), 1);
  EXPECT_EQ(j["direction"].string, "normal");
  EXPECT_EQ(num(j, "vertices"), 6 * 16 + 2);
  EXPECT_EQ(num(j, "faces"), 12 * 16);
  EXPECT_EQ(num(j, "mean_edge_length") > 1.0, true);

  CliRun r = run("noise " + qpath("cube.obj") + " -o " + qpath("b.obj") + " --level 0.3");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("seed 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0.3"), std::string::npos) << r.out;
  EXPECT_EQ(read_text(path("a.obj")), read_text(path("b.obj")));  // same seed, same file

  r = run("noise " + qpath("cube.obj") + " -o " + qpath("c.obj") +
          " --level 0.3 --seed 7 --direction random --impulsive 0.5 --quiet");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_NE(read_text(path("a.obj")), read_text(path("c.obj")));
}

TEST_F(Cli, DenoiseHoldsOutASpikeAndSaysSo) {
  // A cube with one vertex joined to it by a face far away: a scanner's stray point.
  std::string obj = cube_obj(4);
  obj += "v 1000 0 0\nf 1 2 " + std::to_string(6 * 16 + 3) + "\n";
  write_text(path("spike.obj"), obj);
  const Json j = run_json("denoise " + qpath("spike.obj") + " -o " + qpath("out.obj") +
                          " --preset cad --json");
  EXPECT_EQ(num(j, "far_vertices"), 1);
  EXPECT_EQ(num(j, "held_out_faces"), 1);
  const std::string out = read_text(path("out.obj"));
  EXPECT_NE(out.find("\nv 1000 0 0\n"), std::string::npos);  // the spike left where it was
  const CliRun r = run("denoise " + qpath("spike.obj") + " -o " + qpath("out2.obj"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("1 far vertices"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("held out"), std::string::npos) << r.err;
}

// Ctrl-C during a run: the process ends by SIGINT and leaves neither the output nor a temporary
// file. A 173K-face cube on one thread runs ASO's cad preset (70 iterations) for seconds; the
// signal comes after half a second, once the input has been read.
TEST_F(Cli, InterruptLeavesNoPartialOutput) {
  write_text(path("cube.obj"), cube_obj(120));
  const CliRun noise = run("noise " + qpath("cube.obj") + " -o " + qpath("noisy.ply") + " --level 0.3");
  ASSERT_EQ(noise.code, 0) << noise.err;
  const std::string input = path("noisy.ply"), output = path("out.ply");
  std::vector<std::string> args = {cli_, "denoise", input, "-o", output, "--preset", "cad", "-q"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::setenv("OMP_NUM_THREADS", "1", 1);
    ::signal(SIGINT, SIG_DFL);  // as an interactive shell leaves it
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::usleep(500000);
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before the signal (exit "
                                   << (WIFEXITED(status) ? WEXITSTATUS(status) : -1) << ")";
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  for (const auto& entry : fs::directory_iterator(dir_)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "cube.obj" || name == "noisy.ply") << "left behind: " << name;
  }
}

TEST_F(Cli, AutoOnAMeshTooSmallToMeasureUsesTheDefaults) {
  std::ofstream(path("tet.obj")) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                    "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";
  const Json d = run_json("denoise " + qpath("tet.obj") + " -o " + qpath("out.obj") + " --json");
  EXPECT_EQ(d["preset"].string, "auto");
  EXPECT_EQ(d["estimate"].type, Json::Null);
  EXPECT_NE(d["auto_reason"].string.find("no noise estimate"), std::string::npos);
  EXPECT_EQ(num(d, "alpha"), meshdenoise::AsoOptions{}.alpha);  // ASO's defaults
  EXPECT_TRUE(fs::exists(path("out.obj")));
}

TEST_F(Cli, DenoiseReducesNormalErrorAndReportsEverything) {
  make_cube_pair();
  const Json before = run_json("eval " + qpath("noisy.obj") + " --reference " + qpath("cube.obj") +
                               " --json");
  expect_keys(before, {"msae", "mean_angle_deg", "flipped", "ev2", "ev2_bbox", "vertices", "faces"});
  EXPECT_GT(num(before, "msae"), 0.0);
  EXPECT_GT(num(before, "ev2"), 0.0);

  const Json d = run_json("denoise " + qpath("noisy.obj") + " -o " + qpath("out.obj") + " --json");
  expect_keys(d, {"method", "seconds", "seconds_normals", "seconds_vertices", "iterations",
                  "residual", "vertices", "faces", "alpha", "sigma", "penalty", "alpha_bbox",
                  "reoriented_faces", "output", "preset", "parameters", "estimate",
                  "auto_reason", "seconds_auto", "stage_seconds", "stage_counts"});
  EXPECT_GE(num(d, "seconds_auto"), 0.0);
  // The method run here is RHM (below): its stages, and their sum within the total.
  double stages = 0;
  for (const auto& [name, v] : d["stage_seconds"].object) {
    EXPECT_GE(v.number, 0.0) << name;
    stages += v.number;
  }
  EXPECT_GT(d["stage_seconds"].object.size(), 0u);
  EXPECT_LE(stages, num(d, "seconds") * 1.001 + 1e-6);
  EXPECT_EQ(d["preset"].string, "auto");
  EXPECT_EQ(d["output"].string, path("out.obj"));
  EXPECT_EQ(num(d, "vertices"), 6 * 36 + 2);
  EXPECT_EQ(num(d, "faces"), 12 * 36);
  EXPECT_GE(num(d, "iterations"), 1);
  EXPECT_GE(num(d, "seconds"), 0.0);
  EXPECT_EQ(num(d, "reoriented_faces"), 0);
  // Preset auto: what choose_options() gives for the file's mesh, and the estimates it used.
  const meshdenoise::TriMesh noisy = meshdenoise::read_mesh(path("noisy.obj"));
  // With no method option auto may switch method (this cube of flat faces goes to
  // RHM at noise 0.3); the JSON names the method run and has its parameters.
  const meshdenoise::AutoChoice c = meshdenoise::choose_options(noisy.V, noisy.F, "aso");
  const std::string method(meshdenoise::method_name(c.options));
  EXPECT_EQ(method, "rhm") << c.reason;
  EXPECT_EQ(d["method"].string, method);
  for (const auto& p : meshdenoise::method_info(method).parameters) {
    const meshdenoise::ParameterValue v = meshdenoise::get_parameter(c.options, p.name);
    if (const double* x = std::get_if<double>(&v))
      EXPECT_EQ(num(d["parameters"], meshdenoise::snake_name(p.name)), *x) << p.name;
  }
  EXPECT_NEAR(num(d["estimate"], "noise_level"), c.estimate.noise_level, 1e-12);
  EXPECT_NEAR(num(d["estimate"], "feature_score"), c.estimate.feature_score, 1e-12);
  EXPECT_EQ(d["auto_reason"].string, c.reason);
  EXPECT_NE(c.reason.find("method level"), std::string::npos) << c.reason;
  ASSERT_TRUE(fs::exists(path("out.obj")));
  // --method (or any method option) pins the method: ASO's trial only, ASO's result.
  meshdenoise::SelectOptions aso_only;
  aso_only.methods = meshdenoise::SelectMethods::Aso;
  const meshdenoise::AutoChoice ca = meshdenoise::choose_options(noisy.V, noisy.F, "aso", aso_only);
  const Json pinned = run_json("denoise " + qpath("noisy.obj") + " -o " + qpath("pinned.obj") +
                               " --method aso --json");
  EXPECT_EQ(pinned["method"].string, "aso");
  EXPECT_EQ(pinned["auto_reason"].string, ca.reason);
  EXPECT_EQ(ca.reason.find("method level"), std::string::npos) << ca.reason;
  EXPECT_EQ(num(pinned, "alpha"), std::get<double>(meshdenoise::get_parameter(ca.options, "alpha")));
  EXPECT_EQ(num(pinned, "sigma"), std::get<double>(meshdenoise::get_parameter(ca.options, "sigma")));
  EXPECT_GT(num(pinned, "alpha_bbox"), num(pinned, "alpha"));  // bbox diagonal >> mean edge length

  const Json after = run_json("eval " + qpath("out.obj") + " --reference " + qpath("cube.obj") +
                              " --json");
  EXPECT_LT(num(after, "msae"), 0.5 * num(before, "msae"));
  EXPECT_LT(num(after, "mean_angle_deg"), num(before, "mean_angle_deg"));

  // Human output: a summary; --quiet: nothing.
  CliRun r = run("denoise " + qpath("noisy.obj") + " -o " + qpath("out2.obj"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("aso"), std::string::npos);
  EXPECT_NE(r.out.find("iterations"), std::string::npos);
  r = run("denoise " + qpath("noisy.obj") + " -o " + qpath("out3.obj") + " --quiet");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
  // Human eval output names its units.
  r = run("eval " + qpath("out.obj") + " --reference " + qpath("cube.obj"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("rad^2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("degrees"), std::string::npos) << r.out;
}

TEST_F(Cli, AutoIsTheSameOnOneAndTwoThreads) {
  // The trial on patches runs ASO several times; what it picks, and so the output file, must
  // not depend on the thread count.
  make_cube_pair(6);
  std::string reasons[2], files[2];
  for (int t = 1; t <= 2; ++t) {
    const std::string out = path("out" + std::to_string(t) + ".obj");
    const std::string json = path("out" + std::to_string(t) + ".json");
    const std::string command = "OMP_NUM_THREADS=" + std::to_string(t) + " " + quote(cli_) +
                                " denoise " + qpath("noisy.obj") + " -o " + quote(out) +
                                " --json > " + quote(json) + " </dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    const auto j = JsonParser(read_text(json)).parse_document();
    ASSERT_TRUE(j && j->type == Json::Object) << read_text(json);
    reasons[t - 1] = (*j)["auto_reason"].string;
    files[t - 1] = read_text(out);
  }
  EXPECT_NE(reasons[0].find("tried on"), std::string::npos) << reasons[0];
  EXPECT_EQ(reasons[0], reasons[1]);
  EXPECT_EQ(files[0], files[1]);
}

TEST_F(Cli, PresetCadIsExactAndFlagsOverrideAuto) {
  make_cube_pair(4);
  const auto cad = meshdenoise::AsoOptions::preset("cad");
  const Json d = run_json("denoise " + qpath("noisy.obj") + " -o " + qpath("out.obj") +
                          " --preset cad --json");
  EXPECT_EQ(d["preset"].string, "cad");
  EXPECT_EQ(num(d, "alpha"), cad.alpha);
  EXPECT_EQ(num(d, "sigma"), cad.sigma);
  EXPECT_EQ(d["estimate"].type, Json::Null);
  // An explicit flag replaces one field of the auto choice and keeps the others.
  const meshdenoise::TriMesh noisy = meshdenoise::read_mesh(path("noisy.obj"));
  const auto c = meshdenoise::choose_options(noisy.V, noisy.F, "aso");
  const Json e = run_json("denoise " + qpath("noisy.obj") + " -o " + qpath("out.obj") +
                          " --alpha 7.25 --json");
  EXPECT_EQ(e["preset"].string, "auto");
  EXPECT_EQ(num(e, "alpha"), 7.25);
  EXPECT_EQ(num(e, "sigma"), std::get<double>(meshdenoise::get_parameter(c.options, "sigma")));
  // Every method has auto; l0's lambda comes from its rule unless given.
  const auto l = meshdenoise::choose_options(noisy.V, noisy.F, "l0");
  const Json f = run_json("denoise " + qpath("noisy.obj") + " -o " + qpath("out.obj") +
                          " --method l0 --json");
  EXPECT_EQ(f["preset"].string, "auto");
  EXPECT_EQ(num(f["parameters"], "lambda"),
            std::get<double>(meshdenoise::get_parameter(l.options, "lambda")));
}

TEST_F(Cli, ExplicitOptionsOverrideThePreset) {
  make_cube_pair(4);
  const auto smooth = meshdenoise::AsoOptions::preset("smooth");
  const Json d = run_json("denoise " + qpath("noisy.obj") + " -o " + qpath("out.obj") +
                          " --preset smooth --alpha 7.5 --iterations 3 --vertex-iterations 2 "
                          "--operator gradient --fixed-weights --vertex-update sun --json");
  EXPECT_EQ(d["preset"].string, "smooth");
  EXPECT_EQ(num(d, "alpha"), 7.5);
  EXPECT_EQ(num(d, "sigma"), smooth.sigma);
  EXPECT_EQ(num(d, "penalty"), smooth.penalty);
  EXPECT_LE(num(d, "iterations"), 3);
  const Json& p = d["parameters"];
  EXPECT_EQ(num(p, "iterations"), 3);
  EXPECT_EQ(p["operator"].string, "gradient");
  EXPECT_TRUE(p["fixed_weights"].boolean);
  EXPECT_FALSE(p["isotropic"].boolean);
  EXPECT_EQ(p["vertex_update"].string, "sun");
  EXPECT_EQ(num(p, "vertex_iterations"), 2);
  EXPECT_EQ(p["vertex_fidelity"].type, Json::Null);  // applies to zhang only
}

TEST_F(Cli, EveryBaselineRunsWithItsOwnOptions) {
  make_cube_pair(4);
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"bnf-local", "--sigma-s 0.3 --sigma-c 1.5 --iterations 4 --vertex-iterations 3"},
      {"bnf-global", "--lambda 0.05 --sigma-s 0.3"},
      {"tv", "--alpha 10 --penalty 2 --iterations 5"},
      {"l0", "--lambda 0.03 --beta-rate 2"},
      {"rhm", "--iterations 3 --radius 1.5 --sigma-s 0.3 --fairing 0.1 --vertex-iterations 1"}};
  for (const auto& [method, args] : runs) {
    const std::string out = path(method + ".obj");
    const Json d = run_json("denoise " + qpath("noisy.obj") + " -o " + quote(out) + " --method " +
                            method + " " + args + " --json");
    EXPECT_EQ(d["method"].string, method);
    EXPECT_TRUE(fs::exists(out)) << method;
    EXPECT_EQ(d["preset"].string, "auto") << method;  // every method has the auto preset
    if (method == "tv") {
      EXPECT_EQ(num(d, "alpha"), 10);
      EXPECT_EQ(d["sigma"].type, Json::Null);
      EXPECT_GT(num(d, "alpha_bbox"), 10);
    } else {
      EXPECT_EQ(d["alpha"].type, Json::Null) << method;
      EXPECT_EQ(d["alpha_bbox"].type, Json::Null) << method;
    }
  }
  const Json l = run_json("denoise " + qpath("noisy.obj") + " -o " + qpath("x.obj") +
                          " --method bnf-local --sigma-s 0.3 --iterations 2 --json");
  EXPECT_EQ(num(l["parameters"], "sigma_s"), 0.3);
  EXPECT_EQ(num(l["parameters"], "iterations"), 2);
}

TEST_F(Cli, InfoCountsDefects) {
  // Component A: three triangles on edge 0-1 (non-manifold), 6 boundary edges. Component B: a
  // quad (fan-triangulated, 4 boundary edges). Vertex 10 is unreferenced.
  write_text(path("defects.obj"),
             "# hand-written\n"
             "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 -1 0\nv 0.5 0 1\n"
             "v 0 0 5\nv 1 0 5\nv 1 1 5\nv 0 1 5\nv 9 9 9\n"
             "f 1 2 3\nf 2 1 4\nf 1 2 5\n"
             "f 6 7 8 9\n");
  const Json j = run_json("info " + qpath("defects.obj") + " --json");
  expect_keys(j, {"vertices", "faces", "boundary_edges", "nonmanifold_edges", "components",
                  "degenerate_faces", "thin_faces", "mean_edge_length", "inconsistent_edges",
                  "unreferenced_vertices", "non_triangles", "bbox_diagonal", "format"});
  EXPECT_EQ(num(j, "vertices"), 10);
  EXPECT_EQ(num(j, "faces"), 5);
  EXPECT_EQ(num(j, "boundary_edges"), 10);
  EXPECT_EQ(num(j, "nonmanifold_edges"), 1);
  EXPECT_EQ(num(j, "components"), 2);
  EXPECT_EQ(num(j, "component_scale_spread"), 1);  // neither has kScaleSpreadMinFaces faces
  EXPECT_EQ(num(j, "degenerate_faces"), 0);
  EXPECT_EQ(num(j, "inconsistent_edges"), 0);
  EXPECT_EQ(num(j, "unreferenced_vertices"), 1);
  EXPECT_EQ(num(j, "non_triangles"), 1);
  EXPECT_EQ(j["format"].string, "obj");
  const double mean = (1 + 6 * std::sqrt(1.25) + 4 + std::sqrt(2.0)) / 12;  // 12 unique edges
  EXPECT_NEAR(num(j, "mean_edge_length"), mean, 1e-12);
  EXPECT_NEAR(num(j, "bbox_diagonal"), std::sqrt(30.0), 1e-12);  // vertex 10 not counted

  // Too small for the noise estimate: null, not a failure.
  EXPECT_EQ(j["noise_level"].type, Json::Null);
  EXPECT_EQ(j["feature_score"].type, Json::Null);
  EXPECT_EQ(j["outlier_share"].type, Json::Null);
  EXPECT_EQ(j["rms_level"].type, Json::Null);
  EXPECT_EQ(j["detail_ratio"].type, Json::Null);
  EXPECT_EQ(j["detail_share"].type, Json::Null);
  for (const meshdenoise::EstimateField& f : meshdenoise::kEstimateFields)
    EXPECT_EQ(j[std::string(f.key)].type, Json::Null) << f.key;

  const CliRun r = run("info " + qpath("defects.obj"));
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("non-manifold"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("noise level             n/a"), std::string::npos) << r.out;
}

TEST_F(Cli, InfoCountsFoldedFacesAndDenoiseRepairsThem) {
  // A 4 x 4 grid whose vertex (2, 2) is pushed across its neighbour (3, 2): the faces of its fan
  // beyond that neighbour turn over (a planar fan's vertex normals are all +z).
  meshdenoise::TriMesh m = meshdenoise::plane_grid(4);
  m.V(12, 0) += 1.4 / 4;
  int turned = 0;
  for (int f = 0; f < m.F.rows(); ++f) {
    const Eigen::RowVector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    turned += (b - a).cross(c - a).z() < 0;
  }
  ASSERT_GT(turned, 0);
  meshdenoise::write_mesh(path("folded.obj"), m);
  EXPECT_EQ(num(run_json("info " + qpath("folded.obj") + " --json"), "folded_faces"), turned);
  const Json off = run_json("denoise " + qpath("folded.obj") + " -o " + qpath("off.obj") +
                            " --method aso --preset cad --json");
  EXPECT_EQ(off["unfold_input"].type, Json::Null);
  EXPECT_EQ(off["unfold_output"].type, Json::Null);
  const Json both = run_json("denoise " + qpath("folded.obj") + " -o " + qpath("both.obj") +
                             " --method aso --preset cad --unfold both --json");
  const Json& in = both["unfold_input"];
  ASSERT_EQ(in.type, Json::Object);
  EXPECT_EQ(num(in, "folded_faces"), turned);
  EXPECT_EQ(num(in, "folded_faces_left"), 0);
  EXPECT_EQ(num(both["unfold_output"], "folded_faces"), 0);
  EXPECT_EQ(num(run_json("info " + qpath("both.obj") + " --json"), "folded_faces"), 0);
  const CliRun r = run("info " + qpath("folded.obj"));
  EXPECT_NE(r.out.find("folded faces            " + std::to_string(turned)), std::string::npos)
      << r.out;
}

TEST_F(Cli, InfoSaysWhenComponentsDifferInScale) {
  // Two icospheres(2) (320 faces each), one scaled by 0.1: their mean edge lengths 10x apart.
  const meshdenoise::TriMesh s = meshdenoise::icosphere(2);
  meshdenoise::TriMesh m;
  m.V.resize(2 * s.V.rows(), 3);
  m.V << s.V, (0.1 * s.V).rowwise() + Eigen::RowVector3d(5, 0, 0);
  m.F.resize(2 * s.F.rows(), 3);
  m.F << s.F, s.F.array() + static_cast<int>(s.V.rows());
  meshdenoise::write_mesh(path("two.obj"), m);
  EXPECT_NEAR(num(run_json("info " + qpath("two.obj") + " --json"), "component_scale_spread"), 10,
              1e-6);  // OBJ's printed digits
  const CliRun r = run("info " + qpath("two.obj"));
  EXPECT_NE(r.out.find("components              2 (their mean edge lengths up to 10x apart"),
            std::string::npos) << r.out;
  meshdenoise::write_mesh(path("one.obj"), s);
  EXPECT_EQ(run("info " + qpath("one.obj")).out.find("apart"), std::string::npos);
}

TEST_F(Cli, DenoiseUnderAutoSplitsPartsFarApartInScale) {
  // A noisy icosphere(3) beside a copy scaled by 0.01 with the same relative noise: auto denoises
  // them as two parts, each as if alone.
  const meshdenoise::TriMesh a = meshdenoise::test::with_noise(meshdenoise::icosphere(3), 1, 0.3);
  const meshdenoise::TriMesh b = meshdenoise::test::with_noise(meshdenoise::icosphere(3), 2, 0.3);
  meshdenoise::TriMesh m;
  m.V.resize(2 * a.V.rows(), 3);
  m.V << a.V, (0.01 * b.V).rowwise() + Eigen::RowVector3d(5, 0, 0);
  m.F.resize(2 * a.F.rows(), 3);
  m.F << a.F, a.F.array() + static_cast<int>(a.V.rows());
  meshdenoise::WriteOptions binary;
  binary.binary = true;  // exact coordinates
  meshdenoise::write_mesh(path("two.ply"), m, binary);
  meshdenoise::write_mesh(path("one.ply"), a, binary);
  const Json j = run_json("denoise " + qpath("two.ply") + " -o " + qpath("two_out.ply") + " --binary --json");
  ASSERT_EQ(j["parts"].type, Json::Array);
  ASSERT_EQ(j["parts"].array.size(), 2u);
  for (const Json& part : j["parts"].array) {
    EXPECT_EQ(num(part, "faces"), 1280);
    EXPECT_EQ(part["estimate"].type, Json::Object);
    EXPECT_NEAR(num(part["estimate"], "noise_level"), 0.3, 0.06);  // each in its own edge length
  }
  const Json one = run_json("denoise " + qpath("one.ply") + " -o " + qpath("one_out.ply") + " --binary --json");
  EXPECT_EQ(one["parts"].type, Json::Null);
  const meshdenoise::TriMesh two_out = meshdenoise::read_mesh(path("two_out.ply"));
  const meshdenoise::TriMesh one_out = meshdenoise::read_mesh(path("one_out.ply"));
  EXPECT_TRUE(two_out.V.topRows(a.V.rows()) == one_out.V);  // bit for bit
  // preset cad keeps the one mesh (and its one scale).
  const Json cad = run_json("denoise " + qpath("two.ply") + " -o " + qpath("cad.ply") + " --preset cad --json");
  EXPECT_EQ(cad["parts"].type, Json::Null);
}

TEST_F(Cli, InfoEstimatesNoise) {
  make_cube_pair(12);  // noise 0.3 along the normals
  const Json noisy = run_json("info " + qpath("noisy.obj") + " --json");
  EXPECT_NEAR(num(noisy, "noise_level"), 0.3, 0.06);
  EXPECT_GT(num(noisy, "feature_score"), 0.02);
  // Gaussian noise: no outliers, the RMS is the level (estimate.h).
  EXPECT_LT(num(noisy, "outlier_share"), 1e-3);
  EXPECT_NEAR(num(noisy, "rms_level"), num(noisy, "noise_level"), 0.01 * num(noisy, "noise_level"));
  // White noise on flat faces: the residual does not grow with the fit (no detail).
  EXPECT_NEAR(num(noisy, "detail_ratio"), 1.0, 0.1);
  EXPECT_EQ(num(noisy, "detail_share"), 0.0);
  // Every field of the library's estimate, under the one list's keys, in info and in denoise's
  // "estimate" (ints exactly, doubles to the printed digits).
  const meshdenoise::TriMesh m = meshdenoise::read_mesh(path("noisy.obj"));
  const meshdenoise::MeshEstimate e = meshdenoise::estimate(m.V, m.F);
  const Json d = run_json("denoise " + qpath("noisy.obj") + " -o " + qpath("out.obj") +
                          " --iterations 1 --json");
  for (const meshdenoise::EstimateField& f : meshdenoise::kEstimateFields) {
    const double want =
        std::visit([&](auto member) { return static_cast<double>(e.*member); }, f.member);
    EXPECT_NEAR(num(noisy, std::string(f.key)), want, 1e-12 * std::max(1.0, std::abs(want))) << f.key;
    EXPECT_EQ(num(d["estimate"], std::string(f.key)), num(noisy, std::string(f.key))) << f.key;
  }
  const Json clean = run_json("info " + qpath("cube.obj") + " --json");
  EXPECT_LT(num(clean, "noise_level"), 1e-6);
  EXPECT_GT(num(clean, "feature_score"), 0.02);
  const CliRun r = run("info " + qpath("noisy.obj"));
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("noise level"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("feature score"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fine detail             0 %"), std::string::npos) << r.out;
}

TEST_F(Cli, EvalRejectsMismatchedConnectivity) {
  write_text(path("a.obj"), cube_obj(3));
  write_text(path("b.obj"), cube_obj(4));
  expect_error("eval " + qpath("a.obj") + " --reference " + qpath("b.obj"), "connectivity", 1);
  // Same vertex count, one face's corners rotated differently: still a mismatch.
  std::string text = cube_obj(3);
  const auto pos = text.find("\nf ");
  const auto end = text.find('\n', pos + 1);
  std::istringstream face(text.substr(pos + 3, end - pos - 3));
  int x, y, z;
  face >> x >> y >> z;
  text.replace(pos + 1, end - pos - 1,
               "f " + std::to_string(y) + " " + std::to_string(z) + " " + std::to_string(x));
  write_text(path("c.obj"), text);
  expect_error("eval " + qpath("c.obj") + " --reference " + qpath("a.obj") + " --json",
               "face 0", 1);
}

TEST_F(Cli, BadInputFailsCleanlyWithoutOutput) {
  make_cube_pair(3);
  const std::string in = qpath("noisy.obj"), out = qpath("out.obj");
  expect_error("denoise " + qpath("missing.obj") + " -o " + out, "missing.obj", 1);
  write_text(path("mesh.xyz"), "v 0 0 0\n");
  expect_error("denoise " + qpath("mesh.xyz") + " -o " + out, "mesh.xyz", 1);
  expect_error("info " + qpath("missing.obj"), "missing.obj", 1);
  expect_error("noise " + qpath("missing.obj") + " -o " + out + " --level 0.2", "missing.obj", 1);
  expect_error("eval " + in + " --reference " + qpath("missing.obj"), "missing.obj", 1);
  expect_error("denoise " + in + " -o " + qpath("out.xyz"), "out.xyz", 2);
  write_text(path("garbage.obj"), "v 0 0 zero\nf 1 2 3\n");
  expect_error("denoise " + qpath("garbage.obj") + " -o " + out, "garbage.obj", 1);

  expect_error("denoise " + in + " -o " + out + " --alpha abc", "--alpha", 2);
  expect_error("denoise " + in + " -o " + out + " --alpha -1", "alpha", 2);
  expect_error("denoise " + in + " -o " + out + " --method foo", "--method", 2);
  expect_error("denoise " + in + " -o " + out + " --preset sharp", "--preset", 2);
  expect_error("denoise " + in + " -o " + out + " --method l0 --sigma 1", "--sigma", 2);
  expect_error("denoise " + in + " -o " + out + " --method tv --preset cad", "--preset", 2);
  expect_error("denoise " + in + " -o " + out + " --method rhm --vertex-update sun",
               "--vertex-update", 2);
  expect_error("denoise " + in + " -o " + out + " --vertex-update sun --vertex-fidelity 0.1",
               "--vertex-fidelity", 2);
  expect_error("denoise " + in + " -o " + out + " --bogus", "--bogus", 2);
  expect_error("denoise " + in, "--output", 2);
  expect_error("noise " + in + " -o " + out, "--level", 2);
  expect_error("noise " + in + " -o " + out + " --level -1", "level", 2);
  expect_error("noise " + in + " -o " + out + " --level 0.2 --direction up", "--direction", 2);
  expect_error("noise " + in + " -o " + out + " --level 0.2 --seed -1", "--seed", 2);
  expect_error("denoise " + in + " -o " + out + " --method l0 --solver cholesky "
               "--cg-tolerance 1e-8", "--cg-tolerance applies only with --solver cg", 2);
  expect_error("denoise " + in + " -o " + out + " --iterations 2.5", "not an integer", 2);
  expect_error("denoise " + in + " -o " + out + " --method l0 --lambda 1000", "lambda", 2);
  expect_error("denoise " + in + " -o " + out + " --method rhm --radius nan", "radius", 2);
  expect_error("demo -o " + out + " --resolution 2", "resolution", 2);
  expect_error("", "subcommand", 2);
  expect_error("bogus", "unknown command 'bogus'", 2);
  // Unwritable outputs are reported before any work is done.
  expect_error("denoise " + in + " -o " + qpath("no/such/dir/out.obj"), "does not exist", 1);
  expect_error("demo -o " + qpath("no/such/dir/demo.obj"), "does not exist", 1);
  expect_error("noise " + in + " -o " + quote(dir_.string()) + " --level 0.2", "", 2);
  EXPECT_FALSE(fs::exists(path("out.obj")));
  EXPECT_FALSE(fs::exists(path("out.xyz")));
  // Nothing but the inputs is left in the folder (no temporaries of atomic writes either).
  for (const auto& entry : fs::directory_iterator(dir_)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "cube.obj" || name == "noisy.obj" || name == "mesh.xyz" ||
                name == "garbage.obj") << name;
  }
}

TEST_F(Cli, DemoRunsAndImproves) {
  const Json j = run_json("demo -o " + qpath("demo.obj") + " --resolution 8 --json");
  expect_keys(j, {"msae_before", "msae_after", "mean_angle_deg_before", "mean_angle_deg_after",
                  "ev2_bbox_before", "ev2_bbox_after", "seconds", "noise_level", "seed",
                  "preset", "output", "noisy"});
  EXPECT_EQ(num(j, "noise_level"), 0.3);
  EXPECT_EQ(num(j, "seed"), 1);
  EXPECT_EQ(j["preset"].string, "cad");
  EXPECT_LT(num(j, "msae_after"), num(j, "msae_before"));
  EXPECT_LT(num(j, "mean_angle_deg_after"), num(j, "mean_angle_deg_before"));
  EXPECT_TRUE(fs::exists(path("demo.obj")));
  EXPECT_TRUE(fs::exists(path("demo-noisy.obj")));
  EXPECT_EQ(j["noisy"].string, path("demo-noisy.obj"));

  // Default output name in the current folder; human output names units and files.
  const CliRun r = run("demo --resolution 8");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("rad^2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("meshdenoise-demo-noisy.obj"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir_ / "meshdenoise-demo.obj"));
}

}  // namespace

// docs/methods/*.md embed `meshdenoise methods M --markdown`; scripts/update-parameter-docs.sh
// rewrites them, this test fails when a table in a header changed and the docs did not.
TEST_F(Cli, MethodDocsShowTheLibraryTables) {
  for (const meshdenoise::MethodInfo& m : meshdenoise::methods()) {
    const std::string name(m.name);
    const CliRun r = run("methods " + name + " --markdown");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string table = r.out.substr(r.out.find("\n\n") + 2);
    std::vector<std::string> pages{"docs/methods/" + name + ".md"};
    if (name == "aso") pages.push_back("README.md");
    for (const auto& file : pages) {
      const std::string page = read_text(std::string(MESHDENOISE_SOURCE_DIR) + "/" + file);
      const auto begin = page.find("<!-- parameters: " + name + " ");
      ASSERT_NE(begin, std::string::npos) << file;
      const auto body = page.find('\n', begin) + 1;
      const auto end = page.find("<!-- end parameters -->", body);
      EXPECT_EQ(page.substr(body, end - body) + "\n", table)
          << file << ": run scripts/update-parameter-docs.sh";
    }
  }
  const Json j = run_json("methods aso --json");
  EXPECT_EQ(j["method"].string, "aso");
  EXPECT_EQ(j["alpha"]["default"].string, "4 / 8");
  EXPECT_EQ(j["alpha"]["range"].string, "(0, 1e8]");
}

// batch: per-file status, a bad file does not stop the rest, resume skips finished outputs, and
// every output equals what `denoise` writes for the same file and options.
TEST_F(Cli, BatchDenoisesManyFilesAndResumes) {
  make_cube_pair(4);
  fs::create_directories(path("in"));
  fs::copy_file(path("noisy.obj"), path("in/a.obj"));
  write_text(path("in/b.obj"), cube_obj(3));
  write_text(path("in/broken.obj"), "v 0 0 0\nf 1 2 3\n");
  write_text(path("in/notes.txt"), "not a mesh, not listed");
  const std::string args = " --method bnf-local --iterations 3";
  CliRun r = run("batch " + qpath("in") + " -o " + qpath("out") + args + " --json");
  EXPECT_EQ(r.code, 1) << r.err;  // one file failed
  auto parsed = JsonParser(r.out).parse_document();
  ASSERT_TRUE(parsed) << r.out;
  Json s = *parsed;
  EXPECT_EQ(num(s, "done"), 2);
  EXPECT_EQ(num(s, "failed"), 1);
  EXPECT_EQ(num(s, "skipped"), 0);
  EXPECT_EQ(num(s["parameters"], "iterations"), 3);
  ASSERT_TRUE(fs::exists(path("out/batch-summary.json")));
  EXPECT_FALSE(fs::exists(path("out/broken.obj")));
  // batch uses the method's plain defaults (no auto): denoise --preset defaults.
  ASSERT_EQ(run("denoise " + qpath("in/a.obj") + " -o " + qpath("single.obj") + args +
                " --preset defaults").code, 0);
  EXPECT_EQ(read_text(path("out/a.obj")), read_text(path("single.obj")));
  // Re-run: the finished files are skipped, the broken one fails again.
  r = run("batch " + qpath("in") + " -o " + qpath("out") + args);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("skipped  " + path("in/a.obj")), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FAILED   " + path("in/broken.obj")), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0 done, 2 skipped, 1 failed"), std::string::npos) << r.out;
  // Other parameters are not up to date; a list file names inputs relative to itself.
  write_text(path("in/list.txt"), "# two files\na.obj\nb.obj\n");
  s = run_json("batch " + qpath("in/list.txt") + " -o " + qpath("out") +
               " --method bnf-local --iterations 4 --json");
  EXPECT_EQ(num(s, "done"), 2);
  // Method options are checked before any file is touched.
  expect_error("batch " + qpath("in") + " -o " + qpath("out2") + " --method tv --sigma 1", "--sigma", 2);
  EXPECT_FALSE(fs::exists(path("out2")));
}
