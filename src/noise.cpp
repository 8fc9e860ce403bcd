#include "meshdenoise/noise.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "meshdenoise/errors.h"

// Bit-identical output needs every rounding to happen where the source says: no fused
// multiply-add contraction (GCC contracts by default in C++, clang within expressions).
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

namespace meshdenoise {

namespace {

std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

// Natural logarithm from exactly rounded operations only, so it does not depend on the libm:
// x = m 2^e with m in [sqrt(1/2), sqrt(2)), log m = 2 atanh(s), s = (m-1)/(m+1), |s| < 0.172,
// by its odd series to s^23 (truncation below 1e-18 relative). Accurate to about 1 ulp, which is
// all the Gaussian transform needs; what matters is that it is the same everywhere.
double portable_log(double x) {
  int e = 0;
  double m = std::frexp(x, &e);  // exact
  if (m < 0.70710678118654752440) {
    m *= 2;  // exact
    --e;
  }
  const double s = (m - 1) / (m + 1);  // m - 1 exact (Sterbenz)
  const double z = s * s;
  double p = 1.0 / 23;
  for (int k = 21; k >= 1; k -= 2) p = p * z + 1.0 / k;
  // fdlibm's split of ln 2: ln2_hi has trailing zero bits, so e * ln2_hi is exact.
  const double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
  return e * ln2_hi + (2 * s * p + e * ln2_lo);
}

}  // namespace

std::uint64_t Random::splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

Random::Random(std::uint64_t seed) {
  std::uint64_t x = seed;
  for (auto& w : s_) w = splitmix64(x);  // never all zero: splitmix64 is a bijection of a Weyl step
}

std::uint64_t Random::next_u64() {  // xoshiro256**
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Random::uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

std::uint64_t Random::below(std::uint64_t n) {
  if (n == 0) throw InvalidParameterError("Random::below: the range [0, n) is empty (n = 0)");
  // Reject the lowest (2^64 mod n) values so that r % n is exactly uniform.
  const std::uint64_t threshold = (0 - n) % n;
  for (;;) {
    const std::uint64_t r = next_u64();
    if (r >= threshold) return r % n;
  }
}

double Random::gaussian() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  for (;;) {
    const double u = 2 * uniform() - 1, v = 2 * uniform() - 1;
    const double s = u * u + v * v;
    if (s >= 1 || s == 0) continue;
    const double factor = std::sqrt(-2 * portable_log(s) / s);
    spare_ = v * factor;
    has_spare_ = true;
    return u * factor;
  }
}

std::array<double, 3> Random::unit_vector() {
  for (;;) {
    const double a = 2 * uniform() - 1, b = 2 * uniform() - 1;
    const double s = a * a + b * b;
    if (s >= 1) continue;
    const double r = 2 * std::sqrt(1 - s);
    return {a * r, b * r, 1 - 2 * s};
  }
}

void NoiseOptions::validate() const {
  if (!(level > 0 && level <= 1e3))
    throw InvalidParameterError("noise level = " + std::to_string(level) +
                                " is out of range (0, 1e3] (units of the mean edge length)");
  if (!(fraction > 0 && fraction <= 1))
    throw InvalidParameterError("noise fraction = " + std::to_string(fraction) +
                                " is out of range (0, 1]");
  if (direction != NoiseDirection::Normal && direction != NoiseDirection::Random)
    throw InvalidParameterError("noise direction is not Normal or Random");
}

Vertices add_noise(const VerticesRef& V, const FacesRef& F, const NoiseOptions& options) {
  options.validate();
  validate_mesh(TriMeshRef{V, F});
  const double sigma = options.level * mean_edge_length(V, F);
  if (!(sigma > 0)) throw InvalidMeshError("add_noise: the mesh's mean edge length is zero");

  std::vector<char> referenced(static_cast<size_t>(V.rows()), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) referenced[static_cast<size_t>(F(f, k))] = 1;
  std::vector<int> moved;
  for (int v = 0; v < static_cast<int>(V.rows()); ++v)
    if (referenced[static_cast<size_t>(v)]) moved.push_back(v);

  Random rng(options.seed);
  if (options.fraction < 1) {
    // Exactly round(fraction * n) vertices by a partial Fisher-Yates shuffle, then index order.
    const auto n = static_cast<std::uint64_t>(moved.size());
    const auto m = std::min<std::uint64_t>(
        n, static_cast<std::uint64_t>(std::llround(options.fraction * static_cast<double>(n))));
    for (std::uint64_t i = 0; i < m; ++i) std::swap(moved[i], moved[i + rng.below(n - i)]);
    moved.resize(m);
    std::sort(moved.begin(), moved.end());
  }

  std::vector<double> scale(moved.size());
  for (auto& g : scale) g = rng.gaussian() * sigma;

  Vertices out = V;
  if (options.direction == NoiseDirection::Normal) {
    const Vectors N = vertex_normals(V, F);
    for (size_t i = 0; i < moved.size(); ++i)
      for (int c = 0; c < 3; ++c) out(moved[i], c) += scale[i] * N(moved[i], c);
  } else {
    for (size_t i = 0; i < moved.size(); ++i) {
      const std::array<double, 3> d = rng.unit_vector();
      for (int c = 0; c < 3; ++c) out(moved[i], c) += scale[i] * d[static_cast<size_t>(c)];
    }
  }
  return out;
}

}  // namespace meshdenoise
