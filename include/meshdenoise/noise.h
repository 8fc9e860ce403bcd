// Seeded synthetic noise (paper section 5; docs/methods/noise.md). Bit-identical on every machine:
// uses its own generator and Gaussian transform, not std::normal_distribution, and only IEEE
// operations that are exactly rounded (+ - * / sqrt), no libm transcendental functions.
#pragma once

#include <array>
#include <cstdint>

#include "meshdenoise/mesh.h"

namespace meshdenoise {

enum class NoiseDirection {
  Normal,  ///< along the area-weighted vertex normal
  Random,  ///< along a uniformly random unit direction
};

struct NoiseOptions {
  /// k (paper section 5): standard deviation of the Gaussian, in units of the mesh's mean edge
  /// length. Default 0.2 (the paper's Table 1). Range (0, 1e3].
  double level = 0.2;
  /// Displacement direction. Default Normal (the common benchmark sets). With Random, vertex i
  /// moves by the same scalar as with Normal (same seed) times a uniformly random unit vector.
  NoiseDirection direction = NoiseDirection::Normal;
  /// Fraction of the referenced vertices displaced. Default 1 (Gaussian noise on every vertex).
  /// Smaller values give impulsive noise: exactly round(fraction * #referenced) vertices, chosen
  /// uniformly at random by the same seeded generator. Range (0, 1].
  double fraction = 1.0;
  /// Generator seed. Default 1. Any value; equal seeds give bit-identical output.
  std::uint64_t seed = 1;

  /// Throws InvalidParameterError naming the field and its range.
  void validate() const;
};

/// Returns V displaced by noise: vertex i moves by g_i * level * l̄ * d_i, g_i ~ N(0, 1), l̄ the
/// mean edge length of (V, F), d_i the unit vertex normal or a random unit vector. Unreferenced
/// vertices never move (and a vertex whose normal is zero does not move in Normal mode).
/// Draw order: vertex selection (only when fraction < 1), then one Gaussian per moved vertex in
/// increasing index order, then (Random only) one direction per moved vertex in the same order.
/// Throws InvalidParameterError for out-of-range options, InvalidMeshError for an invalid mesh or
/// one whose mean edge length is zero.
Vertices add_noise(const VerticesRef& V, const FacesRef& F, const NoiseOptions& options);

/// The generator behind add_noise, usable wherever reproducible randomness is needed:
/// xoshiro256** (Blackman and Vigna 2018) with its state filled by splitmix64 from the seed.
class Random {
 public:
  explicit Random(std::uint64_t seed);
  /// Next 64 random bits.
  std::uint64_t next_u64();
  /// Uniform double in [0, 1) with 53 random bits.
  double uniform();
  /// Uniform integer in [0, n), unbiased (rejection). InvalidParameterError for n = 0.
  std::uint64_t below(std::uint64_t n);
  /// Standard normal N(0, 1): Marsaglia's polar method, the spare value kept for the next call.
  double gaussian();
  /// Uniform point on the unit sphere (Marsaglia 1972, no trigonometry).
  std::array<double, 3> unit_vector();

  /// One splitmix64 step: advances state and returns the mixed value (the seeding function).
  static std::uint64_t splitmix64(std::uint64_t& state);

 private:
  std::array<std::uint64_t, 4> s_{};
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace meshdenoise
