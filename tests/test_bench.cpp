// `meshdenoise bench`: runs the built CLI on small manifests of generated shapes (no data needed)
// and checks what it writes (CSV, JSON, Markdown, sheets), the tolerance check, manifest errors,
// that the repository's manifests parse, and -- when the shared data is present -- the --quick
// subset of tools/bench/manifests/table1.txt against its recorded tolerances (a few seconds).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.h"

namespace fs = std::filesystem;
using namespace meshdenoise::test;

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// Two shapes x two seeds x three methods, one sweep, sheets on small panels.
const char* kTinyManifest = R"(title Tiny benchmark
cad cube
smooth icosphere
view cube up=z az=30 el=20 detail=0.9,0.1,0.9 zoom=2
method ASO aso preset=kind
method TV tv
method LocalBF bnf-local

experiment main
title Main table
meshes shape:cube:5 shape:icosphere:2
seeds 1 2
methods ASO TV LocalBF
sheets yes
paper shape:cube:5 ASO 1.5 2.5 3.5
quick meshes shape:cube:5
quick seeds 1

experiment sweep
meshes shape:cube:5
method ASO aso alpha=2,8
rows method
columns mesh

experiment grid
kind tune
meshes shape:cube:5
method TV tv alpha=1,4
)";

class Bench : public meshdenoise::test::CliTest {
 protected:
  Bench() : CliTest("bench") {}
  void SetUp() override {
    CliTest::SetUp();
    if (IsSkipped()) return;
    write_text(dir_ / "tiny.txt", kTinyManifest);
  }
};

TEST_F(Bench, WritesCsvJsonMarkdownAndSheets) {
  const CliRun r = run("bench tiny.txt -o out --panel-size 64 -q --jobs 2");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("17 runs (0 failed)"), std::string::npos) << r.out;

  // One CSV line per run: 2 meshes x 2 seeds x 3 methods + 1 x 1 x 2 sweep points + 3 tune points.
  const auto csv = lines_of(read_text(path("out/results.csv")));
  ASSERT_EQ(csv.size(), 1u + 12 + 2 + 3);
  EXPECT_EQ(csv[0].rfind("experiment,mesh,vertices,faces,level,direction,seed,label,method,msae_rad2", 0), 0u);
  for (std::size_t i = 1; i < csv.size(); ++i) EXPECT_TRUE(csv[i].back() == ',') << "no error: " << csv[i];
  // Aggregates over the seeds: 6 + 2 + 3.
  EXPECT_EQ(lines_of(read_text(path("out/summary.csv"))).size(), 1u + 6 + 2 + 3);

  const std::string json = read_text(path("out/results.json"));
  EXPECT_EQ(json.front(), '{');
  EXPECT_NE(json.find("\"runs\": ["), std::string::npos);
  EXPECT_NE(json.find("\"aggregates\": ["), std::string::npos);
  EXPECT_NE(json.find("\"label\": \"ASO alpha=8\""), std::string::npos);
  EXPECT_NE(json.find("\"parameters\": {\"alpha\": 8"), std::string::npos);

  const std::string md = read_text(path("out/README.md"));
  EXPECT_NE(md.find("| mesh (V, F) | ASO | TV | LocalBF |"), std::string::npos) << md;
  EXPECT_NE(md.find("shape:cube:5 (152, 300)"), std::string::npos) << md;
  EXPECT_NE(md.find("<br>*paper 1.50, 2.50; 3.50 s*"), std::string::npos) << md;
  EXPECT_NE(md.find("seeds 1, 2"), std::string::npos);
  EXPECT_NE(md.find("| method | shape:cube:5 (152, 300) |"), std::string::npos) << "sweep layout";
  EXPECT_NE(md.find("| ASO alpha=2 |"), std::string::npos);
  // The tune experiment compares the preset with the best grid point.
  EXPECT_NE(md.find("| TV |"), std::string::npos);
  EXPECT_NE(md.find("best parameters"), std::string::npos);
#ifdef MESHDENOISE_HAVE_RENDER
  // One sheet per mesh of the experiment with sheets, linked from the report.
  EXPECT_NE(r.out.find(", 2 sheets"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(path("out/sheets/main-cube.png")));
  EXPECT_TRUE(fs::exists(path("out/sheets/main-icosphere.png")));
  EXPECT_NE(md.find("![sheets/main-cube.png](sheets/main-cube.png)"), std::string::npos);
  const std::string png = read_text(path("out/sheets/main-cube.png"));
  EXPECT_EQ(png.substr(1, 3), "PNG");
#else
  // Without the renderer: the same numbers, no sheets, and one line saying why.
  EXPECT_NE(r.err.find("comparison sheets skipped: meshdenoise was built without the renderer"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find(", 0 sheets"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("out/sheets/main-cube.png")));
  EXPECT_EQ(md.find("![sheets/"), std::string::npos);
#endif
}

TEST_F(Bench, ResultsAreReproducibleAcrossJobCounts) {
  ASSERT_EQ(run("bench tiny.txt -o a --no-sheets -q --jobs 1").code, 0);
  ASSERT_EQ(run("bench tiny.txt -o b --no-sheets -q --jobs 2").code, 0);
  // Same numbers whatever the scheduling (columns up to the timings).
  auto metrics = [](const std::string& csv) {
    std::string out;
    for (const auto& l : lines_of(csv)) {
      std::vector<std::string> f;
      std::stringstream s(l);
      for (std::string x; std::getline(s, x, ',');) f.push_back(x);
      for (int i = 0; i < 14 && i < static_cast<int>(f.size()); ++i) out += f[i] + ",";
      out += "\n";
    }
    return out;
  };
  EXPECT_EQ(metrics(read_text(path("a/results.csv"))), metrics(read_text(path("b/results.csv"))));
}

TEST_F(Bench, QuickChecksRecordedTolerances) {
  // No tolerance file named: --quick refuses.
  CliRun r = run("bench tiny.txt --quick -o q");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("tolerance file"), std::string::npos) << r.err;

  r = run("bench tiny.txt --quick -o q -q --write-expected exp.tsv --tolerance 0.01");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string expected = read_text(path("exp.tsv"));
  // quick: cube only, seed 1, three methods, two metrics each.
  EXPECT_EQ(std::count(expected.begin(), expected.end(), '\n'), 2 + 6);
  r = run("bench tiny.txt --quick -o q -q --check exp.tsv");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("6 values, 0 outside"), std::string::npos) << r.out;

  // Move one recorded MSAE by 5 %: outside the 1 % tolerance.
  std::string bad;
  for (const auto& l : lines_of(expected)) {
    std::string line = l;
    if (line.find("\tTV\tmsae\t") != std::string::npos) {
      std::vector<std::string> f;
      std::stringstream s(line);
      for (std::string x; std::getline(s, x, '\t');) f.push_back(x);
      f[7] = std::to_string(std::stod(f[7]) * 1.05);
      line.clear();
      for (std::size_t i = 0; i < f.size(); ++i) line += (i ? "\t" : "") + f[i];
    }
    bad += line + "\n";
  }
  write_text(path("bad.tsv"), bad);
  r = run("bench tiny.txt --quick -o q -q --check bad.tsv");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("FAIL main shape:cube:5 0.2 normal seed 1 TV msae"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 outside"), std::string::npos) << r.out;
}

TEST_F(Bench, ManifestErrorsNameTheLine) {
  auto expect = [&](const std::string& text, const std::string& needle) {
    write_text(path("bad.txt"), text);
    const CliRun r = run("bench bad.txt -o out --dry-run");
    EXPECT_EQ(r.code, 2) << text << "\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << text << "\n" << r.err;
  };
  expect("experiment a\nmeshes shape:cube:4\nmethod X aso alpah=3\n", "line 3: method aso has no parameter 'alpah'");
  expect("experiment a\nmeshes shape:cube:4\nmethod X aso alpha=-1\n", "alpha");
  expect("experiment a\nmeshes shape:cube:4\nmethod X nosuch\n", "nosuch");
  expect("experiment a\nmeshes shape:cube:4\nmethods ASO\n", "line 3: no global method labelled 'ASO'");
  expect("bogus 1\n", "line 1: unknown directive 'bogus'");
  expect("experiment a\nmeshes shape:cube:4\nseeds x\nmethod T tv\n", "line 3: seeds: 'x' is not a number");
  expect("experiment a\nmethod T tv\n", "no meshes");
  expect("experiment a\nmeshes shape:cube:4\nmethod T tv\nrows method\ncolumns method\n", "both a row and a column");
  expect("include nothere.txt\n", "nothere.txt");
  const CliRun r = run("bench nothere.txt -o out");
  EXPECT_EQ(r.code, 2);
}

TEST_F(Bench, RepositoryManifestsParse) {
  for (const char* name : {"table1.txt", "studies.txt", "tune.txt", "peers.txt"}) {
    const fs::path manifest = fs::path(MESHDENOISE_SOURCE_DIR) / "tools" / "bench" / "manifests" / name;
    const CliRun r = run("bench " + quote(manifest.string()) + " --dry-run");
    EXPECT_EQ(r.code, 0) << name << "\n" << r.err;
    EXPECT_NE(r.out.find(" runs"), std::string::npos) << r.out;
  }
  const CliRun r = run("bench " +
                       quote((fs::path(MESHDENOISE_SOURCE_DIR) / "tools/bench/manifests/table1.txt").string()) +
                       " --dry-run --quick");
  EXPECT_NE(r.out.find("table1: 2 meshes, 6 methods, 12 runs"), std::string::npos) << r.out;
  const CliRun p = run("bench " +
                       quote((fs::path(MESHDENOISE_SOURCE_DIR) / "tools/bench/manifests/peers.txt").string()) +
                       " --dry-run --quick");
  EXPECT_EQ(p.out, "quick: 1 meshes, 2 methods, 2 runs\n") << p.out << p.err;
}

// The CI subset of the peers manifest: CGAL bilateral (always built) and ASO on fandisk, checked
// against tools/bench/manifests/peers-expected.tsv, so the peer runner stays alive in CI.
TEST_F(Bench, QuickPeersWithinRecordedTolerances) {
  const fs::path data = MESHDENOISE_DATA_DIR;
  if (!fs::is_directory(data / "clean")) GTEST_SKIP() << "shared data not found at " << data;
  const fs::path manifest = fs::path(MESHDENOISE_SOURCE_DIR) / "tools" / "bench" / "manifests" / "peers.txt";
  const CliRun r = run("bench " + quote(manifest.string()) + " --quick -q -o quick-peers --data " +
                       quote(data.string()));
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("2 runs (0 failed)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(": 4 values, 0 outside their tolerance"), std::string::npos) << r.out;
  std::ifstream expected(fs::path(MESHDENOISE_SOURCE_DIR) / "tools/bench/manifests/peers-expected.tsv");
  const std::string tsv((std::istreambuf_iterator<char>(expected)), std::istreambuf_iterator<char>());
  EXPECT_NE(tsv.find("\tCGAL-Bilateral\tmsae\t"), std::string::npos) << "the quick subset lost its peer";
}

// The CI subset of Table 1 on the shared data (fandisk + cube + the fandisk pair, one seed, all
// methods; a few seconds), checked against tools/bench/manifests/quick-expected.tsv.
TEST_F(Bench, QuickTable1WithinRecordedTolerances) {
  const fs::path data = MESHDENOISE_DATA_DIR;
  if (!fs::is_directory(data / "clean")) GTEST_SKIP() << "shared data not found at " << data;
  const fs::path manifest = fs::path(MESHDENOISE_SOURCE_DIR) / "tools" / "bench" / "manifests" / "table1.txt";
  const CliRun r = run("bench " + quote(manifest.string()) + " --quick -q -o quick --data " +
                       quote(data.string()));
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find(" 0 outside their tolerance"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("no recorded values"), std::string::npos) << r.out;
}

}  // namespace
