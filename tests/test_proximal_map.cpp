#include "../src/proximal_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace meshdenoise;
using detail::ProximalMap;

namespace {

// argmin over t >= 0 of phi(t) + r/2 (t - w)^2 by golden-section search (phi convex: unimodal).
template <class Phi>
double brute_force(Phi phi, double r, double w) {
  auto f = [&](double t) { return phi(t) + 0.5 * r * (t - w) * (t - w); };
  double a = 0, b = w + 1;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 200; ++it) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    (f(c) < f(d) ? b : a) = f(c) < f(d) ? d : c;
  }
  return 0.5 * (a + b);
}

}  // namespace

TEST(ProximalMap, EachNormMatchesA1DMinimisationAlongW) {
  // The norms are radial, so the map keeps W's direction and moves only its length; both sides
  // of L1's threshold 1/r and of Huber's knee delta + 1/r (not delta) are sampled.
  const double r = 1.5, delta = 0.2;
  const Eigen::RowVector3d dir = Eigen::RowVector3d(1, -2, 2) / 3.0;
  struct Case {
    RegularizerNorm norm;
    double (*phi)(double);
  };
  const Case cases[] = {
      {RegularizerNorm::L1, [](double t) { return t; }},
      {RegularizerNorm::Quadratic, [](double t) { return 0.5 * t * t; }},
      {RegularizerNorm::Huber, [](double t) { return t <= 0.2 ? t * t / 0.4 : t - 0.1; }},
  };
  for (const Case& c : cases) {
    const ProximalMap prox(c.norm, r, delta);
    for (double w : {0.05, 0.3, 0.6, 0.666, 0.7, 0.8, 0.866, 0.9, 1.0, 2.0, 5.0}) {
      const Eigen::RowVector3d P = prox(w * dir);
      const double want = brute_force(c.phi, r, w);
      EXPECT_NEAR(P.norm(), want, 1e-7) << enum_name(c.norm) << " |W| = " << w;
      if (want > 1e-6) EXPECT_NEAR((P / P.norm() - dir).norm(), 0.0, 1e-12);
    }
  }
  // Huber's knee: below delta + 1/r the scaling, |P| = delta exactly there, shrinkage above.
  const ProximalMap huber(RegularizerNorm::Huber, r, delta);
  EXPECT_NEAR(huber((delta + 1 / r) * dir).norm(), delta, 1e-12);
  EXPECT_NEAR(huber(0.5 * dir).norm(), 0.5 * r * delta / (r * delta + 1), 1e-15);
}
