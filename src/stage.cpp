#include "meshdenoise/stage.h"

namespace meshdenoise {
namespace {

template <class T>
void add(std::vector<std::pair<std::string, T>>& list, std::string_view name, T value) {
  for (auto& [n, v] : list)
    if (n == name) {
      v += value;
      return;
    }
  list.emplace_back(std::string(name), value);
}

template <class T>
T find(const std::vector<std::pair<std::string, T>>& list, std::string_view name) {
  for (const auto& [n, v] : list)
    if (n == name) return v;
  return T{};
}

}  // namespace

void StageProfile::add_seconds(std::string_view name, double s) { add(seconds, name, s); }
void StageProfile::add_count(std::string_view name, long long n) { add(counts, name, n); }
double StageProfile::seconds_of(std::string_view name) const { return find(seconds, name); }
long long StageProfile::count_of(std::string_view name) const { return find(counts, name); }

void StageProfile::merge(const StageProfile& other, std::string_view prefix) {
  const std::string p = std::string(prefix) + "/";
  for (const auto& [n, v] : other.seconds) add_seconds(p + n, v);
  for (const auto& [n, v] : other.counts) add_count(p + n, v);
}

}  // namespace meshdenoise
