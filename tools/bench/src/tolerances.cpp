// The tolerance files of --quick: checking runs against recorded values, and recording them.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "meshdenoise/errors.h"
#include "meshdenoise_bench/bench.h"
#include "meshdenoise_tools/common.h"
#include "meshdenoise_tools/json.h"

namespace meshdenoise::tools::bench {

namespace {
const Run* find_run(const Results& res, const std::vector<std::string>& f) {
  for (const Run& r : res.runs) {
    const Case& c = res.cases[r.case_index];
    const Experiment& e = res.effective[r.experiment];
    if (e.name == f[0] && c.mesh == f[1] && level_text(c) == f[2] && c.direction == f[3] &&
        std::to_string(c.seed) == f[4] && e.methods[r.method].label == f[5])
      return &r;
  }
  return nullptr;
}
}  // namespace

int check_expected(const Results& res, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError("tolerance file '" + path + "': cannot open it");
  int checked = 0, bad = 0, lineno = 0;
  std::string line;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::string item;
    std::istringstream s(line);
    while (std::getline(s, item, '\t')) f.push_back(item);
    if (f.size() != 9)
      throw IoError("tolerance file '" + path + "' line " + std::to_string(lineno) +
                    ": expected 9 tab-separated fields");
    const Run* r = find_run(res, f);
    const std::string where = f[0] + " " + f[1] + " " + f[2] + " " + f[3] + " seed " + f[4] + " " + f[5];
    if (!r) {
      const bool ran = std::any_of(res.experiments.begin(), res.experiments.end(),
                                   [&](int ei) { return res.effective[ei].name == f[0]; });
      if (ran) {  // the experiment ran but lost this run: a renamed label, a dropped mesh
        std::cout << "FAIL " << where << ": no such run\n";
        ++bad;
      }
      continue;
    }
    ++checked;
    const double expected = std::stod(f[7]), rel = std::stod(f[8]);
    if (!r->error.empty()) {
      std::cout << "FAIL " << where << ": run failed: " << r->error << "\n";
      ++bad;
      continue;
    }
    const double got = f[6] == "msae" ? r->msae : f[6] == "ev2_bbox" ? r->ev2_bbox : NAN;
    if (!std::isfinite(got))
      throw IoError("tolerance file '" + path + "' line " + std::to_string(lineno) +
                    ": metric '" + f[6] + "' is not msae or ev2_bbox");
    const double dev = std::abs(got - expected) / std::max(std::abs(expected), 1e-300);
    if (dev > rel) {
      ++bad;
      std::cout << "FAIL " << where << " " << f[6] << ": " << fmt(got, 6) << ", expected "
                << fmt(expected, 6) << " within " << fmt(rel * 100, 3) << "% (off by "
                << fmt(dev * 100, 3) << "%)\n";
    }
  }
  const int expected_here = 2 * static_cast<int>(res.runs.size());
  if (checked < expected_here) {
    std::cout << "note: " << (expected_here - checked) / 2 << " of " << expected_here / 2
              << " runs have no recorded values in " << path << " (regenerate it with "
              << "--write-expected when methods change on purpose)\n";
  }
  std::cout << "quick check against " << path << ": " << checked << " values, " << bad
            << " outside their tolerance" << std::endl;
  return bad;
}

void write_expected(const Results& res, const std::string& path, double rel,
                    const std::string& command) {
  std::ofstream out(path);
  if (!out) throw IoError("cannot write tolerance file '" + path + "'");
  out << "# meshdenoise bench tolerances: experiment, mesh, level, direction, seed, label, "
         "metric, value, relative tolerance (tab-separated)\n# written by: " << command << "\n";
  for (const Run& r : res.runs) {
    if (!r.error.empty()) continue;
    const Case& c = res.cases[r.case_index];
    const Experiment& e = res.effective[r.experiment];
    const std::string head = e.name + "\t" + c.mesh + "\t" + level_text(c) + "\t" + c.direction +
                             "\t" + std::to_string(c.seed) + "\t" + e.methods[r.method].label + "\t";
    out << head << "msae\t" << json_number(r.msae) << "\t" << rel << "\n";
    out << head << "ev2_bbox\t" << json_number(r.ev2_bbox) << "\t" << rel << "\n";
  }
  if (!out) throw IoError("cannot write tolerance file '" + path + "'");
}

}  // namespace meshdenoise::tools::bench
