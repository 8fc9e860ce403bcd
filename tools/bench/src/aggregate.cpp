// aggregate(): the runs of one experiment, case and method, summarised over the seeds.
#include <cmath>
#include <map>
#include <tuple>

#include "meshdenoise_bench/bench.h"

namespace meshdenoise::tools::bench {

namespace {

Stat stat_of(const std::vector<double>& v) {
  Stat s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  for (double x : v) s.mean += x;
  s.mean /= s.n;
  if (s.n > 1) {
    double q = 0;
    for (double x : v) q += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(q / (s.n - 1));
  }
  return s;
}

}  // namespace

std::vector<Aggregate> aggregate(const Results& res) {
  using Key = std::tuple<int, std::string, bool, double, std::string, int>;
  std::map<Key, std::vector<const Run*>> groups;
  std::vector<Key> order;
  for (const Run& r : res.runs) {
    const Case& c = res.cases[r.case_index];
    Key k{r.experiment, c.mesh, c.published, c.level, c.direction, r.method};
    if (!groups.count(k)) order.push_back(k);
    groups[k].push_back(&r);
  }
  std::vector<Aggregate> out;
  for (const Key& k : order) {
    const auto& runs = groups[k];
    Aggregate a;
    a.experiment = std::get<0>(k);
    a.mesh = std::get<1>(k);
    a.published = std::get<2>(k);
    a.level = std::get<3>(k);
    a.direction = std::get<4>(k);
    a.method = std::get<5>(k);
    const Case& c0 = res.cases[runs.front()->case_index];
    a.vertices = static_cast<int>(c0.clean->V.rows());
    a.faces = static_cast<int>(c0.clean->F.rows());
    std::vector<double> msae, angle, ev2b, ev2, sec, cpu, flipped;
    for (const Run* r : runs) {
      a.seeds.push_back(res.cases[r->case_index].seed);
      if (!r->error.empty()) {
        a.errors.push_back(r->error);
        continue;
      }
      msae.push_back(r->msae);
      angle.push_back(r->mean_angle_deg);
      ev2b.push_back(r->ev2_bbox);
      ev2.push_back(r->ev2);
      sec.push_back(r->seconds);
      cpu.push_back(r->cpu_seconds);
      flipped.push_back(r->flipped);
    }
    a.msae = stat_of(msae);
    a.mean_angle = stat_of(angle);
    a.ev2_bbox = stat_of(ev2b);
    a.ev2 = stat_of(ev2);
    a.seconds = stat_of(sec);
    a.cpu_seconds = stat_of(cpu);
    a.flipped = stat_of(flipped);
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace meshdenoise::tools::bench
