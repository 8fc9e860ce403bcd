#include "meshdenoise/estimate.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "meshdenoise/errors.h"
#include "meshdenoise/neighborhoods.h"
#include "meshdenoise/shapes.h"
#include "meshdenoise/topology.h"

namespace meshdenoise {

namespace {

constexpr double kPi = std::numbers::pi;
// Passes of uniform 1-ring averaging of the vertex normals that give the fits' frames. A frame
// computed from the ring's own noisy faces is correlated with their noise and makes the
// residuals read low (by 7 % at level 0.8 with the bilateral normals); averaging wider fixes it.
constexpr int kFramePasses = 8;
// Width of the Gaussian weight of a ring point, relative to the RMS distance of the ring's
// points from the centre: fits local detail better than uniform weights (a clean bunny reads
// 0.028 instead of 0.032) at the price of more variance, which the hat value accounts for.
constexpr double kWeightWidth = 0.7;
// A one-sided fit replaces the whole-ring fit when the ring's residual variance exceeds this
// many times the noise variance: a feature the fit cannot follow (noise alone exceeds it at a few
// per cent of the vertices, where the side fit is then an equally good fit). 3 let features
// through at level 0.2-0.5 (CAD read 5-10 % high).
constexpr double kFeatureVariance = 2.0;
// Extra smoothing passes of the normals for the feature score (see there).
constexpr int kFeaturePasses = 6;
// Residuals beyond this many standard deviations are outliers to the scale estimate.
constexpr double kTrim = 5.0;
// Excess kurtosis of g u, g ~ N(0, 1), u ~ U(-1, 1): the normal component of random-direction
// noise (E g^4 E u^4 / (E g^2 E u^2)^2 - 3 = 3 (1/5) / (1/9) - 3).
constexpr double kRandomKurtosis = 2.4;
// Excess kurtosis below this reads as no tangential noise (see the estimate).
constexpr double kKurtosisMargin = 0.5;
// Vertices sampled for the detail ratio (detail_ratio): its deviations are MADs, within a few per
// cent at this many samples.
constexpr int kDetailSamples = 3000;
// Fewer vertices with both fits than this: too few for a ratio that can set the level to 0.
constexpr size_t kMinDetailSamples = 100;
// Growth of fine detail's variance from the 2-ring fit to the 3-ring fit, (3/2)^3: with the
// 2-ring residual s^2 = sigma^2 + D and the 3-ring's sigma^2 + g D, the noise is
// sigma = s sqrt((g - r) / (g - 1)) for the ratio r of the two. Read off clean meshes (r 2.1-5.8
// on the shared organic ones, detail growing about like the cube of the ring's radius); a growth
// that differs makes clean detail read a little above 0 (slower) or the noise read low (faster:
// bumps of wavelength 6 at noise 0.05 read 0.01; three scales, fitting the growth, did worse).
constexpr double kDetailGrowth = 3.375;
// Ratios up to 1 + this read as no detail: normal noise reads 0.97-1.05 on the shared meshes,
// and the estimate should not move with the sampling error of a noisy input's ratio.
constexpr double kRatioTolerance = 0.1;

// Faces sharing a vertex with each face (itself included), CSR, weighted by area times the number
// of shared vertices: the face itself counts 3, edge neighbours 2, vertex neighbours 1 (at a
// vertex of more than kMaxRingValence faces only f and the faces across its edges there count).
struct FaceRing {
  std::vector<int> offsets, faces;
  std::vector<double> weights;
};

FaceRing face_ring(const FacesRef& F, const Eigen::VectorXd& A, const Topology& topo) {
  const int nf = static_cast<int>(F.rows());
  FaceRing r;
  r.offsets.assign(static_cast<size_t>(nf) + 1, 0);
  r.faces.reserve(static_cast<size_t>(nf) * 13);
  r.weights.reserve(static_cast<size_t>(nf) * 13);
  std::vector<int> slot(static_cast<size_t>(nf), -1);  // position of g in f's list, or -1
  for (int f = 0; f < nf; ++f) {
    const size_t begin = r.faces.size();
    auto add = [&](int g) {
      if (slot[g] < 0) {
        slot[g] = static_cast<int>(r.faces.size());
        r.faces.push_back(g);
        r.weights.push_back(0);
      }
      r.weights[static_cast<size_t>(slot[g])] += A(g);
    };
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k);
      if (topo.vertex_face_offsets[v + 1] - topo.vertex_face_offsets[v] > kMaxRingValence) {
        add(f);  // f and the faces across its edges at v only (neighborhoods.h)
        for (int side = 1; side <= 2; ++side)
          if (const int h = topo.face_neighbors(f, (k + side) % 3); h >= 0) add(h);
        continue;
      }
      for (int q = topo.vertex_face_offsets[v]; q < topo.vertex_face_offsets[v + 1]; ++q)
        add(topo.vertex_faces[q]);
    }
    for (size_t p = begin; p < r.faces.size(); ++p) slot[r.faces[p]] = -1;
    r.offsets[f + 1] = static_cast<int>(r.faces.size());
  }
  return r;
}

// Bilateral smoothing of unit face normals over the face ring (ring weight times a Gaussian of
// width sigma on |n_f - n_g|). The normals must be consistently oriented. The Gaussian
// exp((n_f . n_g - 1) / sigma^2) is tabulated over the dot product: exp() was a third of the
// estimate's time; linear interpolation on 4096 steps is within 1e-5 of it.
// Row-major: a neighbour's normal is one cache line instead of three (the ring gathers were
// 37 % of the estimate at 1.1M faces); the same operations, the same bits.
using RowNormals = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
RowNormals smooth_face_normals(RowNormals M, const FaceRing& ring, int iterations, double sigma) {
  const int nf = static_cast<int>(M.rows());
  constexpr int steps = 4096;
  std::vector<double> table(steps + 2);
  for (int k = 0; k <= steps + 1; ++k)
    table[static_cast<size_t>(k)] = std::exp((2.0 * k / steps - 2) / (sigma * sigma));
  RowNormals next(nf, 3);
  for (int it = 0; it < iterations; ++it) {
#pragma omp parallel for schedule(static)
    for (int f = 0; f < nf; ++f) {
      const Eigen::RowVector3d m = M.row(f);
      if (m.squaredNorm() == 0) {
        next.row(f).setZero();
        continue;
      }
      Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
      for (int p = ring.offsets[f]; p < ring.offsets[f + 1]; ++p) {
        const Eigen::RowVector3d n = M.row(ring.faces[p]);
        const double x = std::clamp((m.dot(n) + 1) * (steps / 2.0), 0.0, double{steps});
        const int k = static_cast<int>(x);
        sum += (ring.weights[p] * (table[k] + (x - k) * (table[k + 1] - table[k]))) * n;
      }
      const double len = sum.norm();
      next.row(f) = len > 0 ? Eigen::RowVector3d(sum / len) : m;
    }
    std::swap(M, next);
  }
  return M;
}

// Uniform averaging of unit vertex normals over the edge neighbours, `passes` times.
Vectors smooth_vertex_normals(Vectors N, const VertexNeighbors& g, int passes) {
  const int nv = static_cast<int>(N.rows());
  const auto& offsets = g.offsets;
  const auto& adjacent = g.neighbors;
  Vectors next(nv, 3);
  for (int it = 0; it < passes; ++it) {
#pragma omp parallel for schedule(static)
    for (int v = 0; v < nv; ++v) {
      Eigen::RowVector3d sum = N.row(v);
      for (int q = offsets[v]; q < offsets[v + 1]; ++q) sum += N.row(adjacent[q]);
      const double len = sum.norm();
      next.row(v) = len > 0 ? Eigen::RowVector3d(sum / len) : Eigen::RowVector3d::Zero();
    }
    std::swap(N, next);
  }
  return N;
}

struct Fit {
  bool ok = false;
  double z = 0;         // residual of the centre / sqrt(1 + H00), units of the input mean edge
  double var = 0;       // residual variance of the fitted points, same units squared
  double kurtosis = 0;  // (1 + sum a^4) / (1 + sum a^2)^2, a the centre's hat row (see below)
};

struct FitScratch {
  std::vector<std::array<double, 4>> points;  // u, v, h, weight (capacity reused across fits)
};

template <int P>
Eigen::Matrix<double, P, 1> basis(double u, double v) {
  Eigen::Matrix<double, P, 1> x;
  if constexpr (P == 10) x << 1, u, v, u * u, u * v, v * v, u * u * u, u * u * v, u * v * v, v * v * v;
  else if constexpr (P == 6) x << 1, u, v, u * u, u * v, v * v;
  else x << 1, u, v;
  return x;
}

// Weighted least-squares height field h(u, v) over the plane through p normal to n, fitted to
// the ring points only: the centre's offset from it is the residual r = h_p - sum_j a_j h_j, so
// Var(r) = sigma^2 (1 + sum a_j^2) for independent noise of deviation sigma along n, whatever the
// ring's size, shape and weights; z = r / sqrt(1 + sum a^2) has deviation sigma. Linear terms
// make the residual insensitive to a tilted frame. P = 10 cubic, 6 quadric, 3 plane.
enum class RingWeights { Gaussian, Uniform };
template <int P>
Fit fit_height(const VerticesRef& V, const std::vector<int>& ring, const Eigen::RowVector3d& p,
               const Eigen::RowVector3d& n, double L, FitScratch& s, RingWeights weights) {
  using Vec = Eigen::Matrix<double, P, 1>;
  using Mat = Eigen::Matrix<double, P, P>;
  const Eigen::RowVector3d t1 =
      (std::abs(n(0)) < 0.6 ? Eigen::RowVector3d(1, 0, 0) : Eigen::RowVector3d(0, 1, 0))
          .cross(n)
          .normalized();
  const Eigen::RowVector3d t2 = n.cross(t1);
  auto& pts = s.points;
  pts.clear();
  double r2 = 0;
  for (const int j : ring) {
    const Eigen::RowVector3d d = (V.row(j) - p) / L;
    const double u = d.dot(t1), v = d.dot(t2);
    pts.push_back({u, v, d.dot(n), 0.0});
    r2 += u * u + v * v;
  }
  const double width2 = kWeightWidth * kWeightWidth * r2 / static_cast<double>(pts.size());
  if (!(width2 > 0)) return {};
  Mat G = Mat::Zero();
  Vec b = Vec::Zero();
  for (auto& q : pts) {
    q[3] = weights == RingWeights::Uniform ? 1.0
                                           : std::exp(-(q[0] * q[0] + q[1] * q[1]) / (2 * width2));
    const Vec x = basis<P>(q[0], q[1]);
    G.template selfadjointView<Eigen::Lower>().rankUpdate(x, q[3]);
    b += (q[3] * q[2]) * x;
  }
  const Eigen::LDLT<Mat, Eigen::Lower> ldlt(G);
  const Vec D = ldlt.vectorD();
  if (ldlt.info() != Eigen::Success || !(D.minCoeff() > 1e-9 * D.cwiseAbs().maxCoeff())) return {};
  const Vec beta = ldlt.solve(b);
  const Vec g = ldlt.solve(Vec::Unit(0));  // the centre's hat row: a_j = w_j g . x_j
  double a2 = 0, a4 = 0, rss = 0, sw = 0, sw2 = 0;
  for (const auto& q : pts) {
    const Vec x = basis<P>(q[0], q[1]);
    const double a = q[3] * g.dot(x), r = q[2] - beta.dot(x);
    a2 += a * a;
    a4 += a * a * a * a;
    rss += q[3] * r * r;
    sw += q[3];
    sw2 += q[3] * q[3];
  }
  const double neff = sw * sw / sw2;  // effective number of points
  Fit fit;
  fit.ok = true;
  fit.z = -beta(0) / std::sqrt(1 + a2);
  fit.var = neff > P + 0.5 ? rss / sw * neff / (neff - P) : 0;
  fit.kurtosis = (1 + a4) / ((1 + a2) * (1 + a2));
  return fit;
}

Fit fit_height(const VerticesRef& V, const std::vector<int>& ring, const Eigen::RowVector3d& p,
               const Eigen::RowVector3d& n, double L, FitScratch& scratch) {
  constexpr RingWeights w = RingWeights::Gaussian;
  if (ring.size() >= 16) return fit_height<10>(V, ring, p, n, L, scratch, w);
  if (ring.size() >= 10) return fit_height<6>(V, ring, p, n, L, scratch, w);
  if (ring.size() >= 5) return fit_height<3>(V, ring, p, n, L, scratch, w);
  return {};
}

// Does a face around vertex j have a smoothed normal (M) within the feature angle of c: is j on
// the side of a sharp feature that c faces?
bool on_side(const Topology& topo, const RowNormals& M, int j, const Eigen::RowVector3d& c,
             double cos_side) {
  for (int q = topo.vertex_face_offsets[j]; q < topo.vertex_face_offsets[j + 1]; ++q)
    if (M.row(topo.vertex_faces[q]).dot(c) > cos_side) return true;
  return false;
}

// 1.4826 x the median absolute deviation from the median (the Gaussian's deviation); 0 if empty.
double mad_scale(std::vector<double> z) {
  if (z.empty()) return 0;
  const auto mid = z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2);
  std::nth_element(z.begin(), mid, z.end());
  const double median = *mid;
  for (double& x : z) x = std::abs(x - median);
  std::nth_element(z.begin(), mid, z.end());
  return 1.482602218505602 * *mid;
}

// The ratio r = s3^2 / s2^2 of the deviations of a centre's offset from a quadric fitted to its
// 3-ring and to its 2-ring (uniform weights, the centre left out, normalised by its hat row as
// in fit_height), on kDetailSamples evenly spaced vertices. White noise reads the same at both
// sizes (r = 1); detail finer than the fit grows with the neighbourhood (r 2.1-5.8 on the clean
// shared organic meshes), so r tells what share of the 2-ring residual is detail.
double detail_ratio(const VerticesRef& V, const Topology& topo, const VertexNeighbors& g,
                    const Vectors& frame, const RowNormals& M, double cos_side, double L) {
  const int nv = static_cast<int>(V.rows());
  const int n = std::min(nv, kDetailSamples);
  constexpr double unset = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> z2(static_cast<size_t>(n), unset), z3(static_cast<size_t>(n), unset);
#pragma omp parallel
  {
    std::vector<int> mark(static_cast<size_t>(nv), -1), ring, frontier, next;
    FitScratch scratch;
#pragma omp for schedule(dynamic, 64)
    for (int k = 0; k < n; ++k) {
      const int i = static_cast<int>((2LL * k + 1) * nv / (2LL * n));
      if (frame.row(i).squaredNorm() == 0) continue;
      // Only the centre's side of a sharp feature: creases within the 3-ring would otherwise
      // read as detail that grows with the ring (a mesh dense with features, as cheese, read 0).
      Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
      double best = -2;
      for (int q = topo.vertex_face_offsets[i]; q < topo.vertex_face_offsets[i + 1]; ++q) {
        const Eigen::RowVector3d m = M.row(topo.vertex_faces[q]);
        if (m.squaredNorm() > 0 && m.dot(frame.row(i)) > best) {
          best = m.dot(frame.row(i));
          c = m;
        }
      }
      if (best == -2) continue;
      ring.clear();
      frontier.assign(1, i);
      mark[i] = i;
      for (int depth = 1; depth <= 3; ++depth) {
        next.clear();
        for (const int v : frontier) {
          if (v != i && g.offsets[v + 1] - g.offsets[v] > kMaxRingValence) continue;  // as above
          for (int q = g.offsets[v]; q < g.offsets[v + 1]; ++q)
            if (const int u = g.neighbors[q]; mark[u] != i) {
              mark[u] = i;
              if (on_side(topo, M, u, c, cos_side)) next.push_back(u);
            }
        }
        ring.insert(ring.end(), next.begin(), next.end());
        std::swap(frontier, next);
        if (depth < 2) continue;
        constexpr RingWeights uniform = RingWeights::Uniform;
        const Fit fit = ring.size() < 12
                            ? Fit{}
                            : fit_height<6>(V, ring, V.row(i), frame.row(i), L, scratch, uniform);
        if (!fit.ok) break;
        (depth == 2 ? z2 : z3)[static_cast<size_t>(k)] = fit.z;
      }
    }
  }
  // Both scales over the same vertices.
  std::vector<double> a, b;
  for (int k = 0; k < n; ++k)
    if (!std::isnan(z3[static_cast<size_t>(k)])) {
      a.push_back(z2[static_cast<size_t>(k)]);
      b.push_back(z3[static_cast<size_t>(k)]);
    }
  if (a.size() < kMinDetailSamples) return 1.0;
  const double s2 = mad_scale(a), s3 = mad_scale(b);
  return s2 > 0 ? s3 * s3 / (s2 * s2) : 1.0;
}

// Robust standard deviation of zero-mean samples: RMS of those within kTrim deviations,
// iterated from the MAD, corrected for the Gaussian's trimmed tails. Unlike the MAD it is right
// for the heavier-tailed normal component of random-direction noise too (the MAD reads 17 % low).
double robust_scale(const std::vector<double>& z) {
  std::vector<double> a(z.size());
  for (size_t i = 0; i < z.size(); ++i) a[i] = std::abs(z[i]);
  const auto mid = a.begin() + static_cast<std::ptrdiff_t>(a.size() / 2);
  std::nth_element(a.begin(), mid, a.end());
  double s = 1.482602218505602 * *mid;
  const double c = kTrim;
  const double kept_variance = 1 - 2 * c * std::exp(-c * c / 2) / std::sqrt(2 * kPi) /
                                       std::erf(c / std::numbers::sqrt2);
  for (int it = 0; it < 50 && s > 0; ++it) {
    double sum = 0;
    long long n = 0;
    for (const double x : z)
      if (std::abs(x) < c * s) {
        sum += x * x;
        ++n;
      }
    const double next = std::sqrt(sum / static_cast<double>(n) / kept_variance);
    const bool done = std::abs(next - s) <= 1e-9 * s;
    s = next;
    if (done) break;
  }
  return s;
}

// E |(1, 0) + sqrt(2) k (Z1, Z2)|, Z ~ N(0, I): the mean length, in units of the clean edge, of
// an edge whose two ends move tangentially by independent Gaussians of deviation k per axis.
// Gauss-Hermite quadrature, 40 x 40 nodes (from the Golub-Welsch eigenproblem).
double tangential_inflation(double k) {
  static const auto rule = [] {
    constexpr int n = 40;
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
    for (int i = 1; i < n; ++i) J(i, i - 1) = J(i - 1, i) = std::sqrt(i / 2.0);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(J);
    std::vector<std::array<double, 2>> r(n);  // node x_i, weight w_i / sqrt(pi)
    for (int i = 0; i < n; ++i)
      r[static_cast<size_t>(i)] = {es.eigenvalues()(i), es.eigenvectors()(0, i) * es.eigenvectors()(0, i)};
    return r;
  }();
  if (!(k > 0)) return 1;
  double sum = 0;
  for (const auto& [x, wx] : rule)
    for (const auto& [y, wy] : rule) {  // Z = sqrt(2) x, so sqrt(2) k Z = 2 k x
      sum += wx * wy * std::hypot(1 + 2 * k * x, 2 * k * y);
    }
  return sum;
}

}  // namespace

void EstimateOptions::validate() const {
  if (smoothing_iterations < 0 || smoothing_iterations > 100)
    throw InvalidParameterError("smoothing_iterations = " + std::to_string(smoothing_iterations) +
                                " is out of range [0, 100]");
  if (!(smoothing_sigma > 0 && smoothing_sigma <= 10))
    throw InvalidParameterError("smoothing_sigma = " + std::to_string(smoothing_sigma) +
                                " is out of range (0, 10]");
  if (max_faces != 0 && !(max_faces >= 10000 && max_faces <= 1000000000))
    throw InvalidParameterError("max_faces = " + std::to_string(max_faces) +
                                " is out of range: 0 or [10000, 1e9]");
  if (!(feature_angle_deg >= 5 && feature_angle_deg <= 85))
    throw InvalidParameterError("feature_angle_deg = " + std::to_string(feature_angle_deg) +
                                " is out of range [5, 85]");
}

namespace {

// The patches of a sampled estimate as one mesh of disjoint components (two patches that meet
// both keep the faces they share). Patches cut short by a small component are kept: debris is
// part of what is measured. Empty when the patches hold fewer than half the faces asked for
// (a mesh of many tiny components), where the whole mesh is measured instead.
TriMesh estimate_patches(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                         int max_faces) {
  const long long nf = F.rows();
  const int per_patch = max_faces / kEstimatePatches;
  std::vector<TriMesh> parts;
  Eigen::Index nv = 0, total = 0;
  for (int p = 0; p < kEstimatePatches; ++p) {
    const int seed = static_cast<int>((2LL * p + 1) * nf / (2LL * kEstimatePatches));
    parts.push_back(connected_patch(V, F, topo, seed, per_patch));
    nv += parts.back().V.rows();
    total += parts.back().F.rows();
  }
  if (2 * total < max_faces) return {};
  TriMesh out{Vertices(nv, 3), Faces(total, 3)};
  Eigen::Index v = 0, f = 0;
  for (const TriMesh& m : parts) {
    out.V.middleRows(v, m.V.rows()) = m.V;
    out.F.middleRows(f, m.F.rows()) = m.F.array() + static_cast<int>(v);
    v += m.V.rows();
    f += m.F.rows();
  }
  return out;
}

// estimate() once its arguments are checked (the options, the mesh, topo built for it).
MeshEstimate estimate_checked(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                              const EstimateOptions& options) {
  const double L = mean_edge_length(V, F);
  if (!(L > 0)) throw InvalidMeshError("estimate: the mesh's mean edge length is zero");
  const int nv = static_cast<int>(V.rows());
  if (options.max_faces > 0 && F.rows() > options.max_faces) {
    const TriMesh sample = estimate_patches(V, F, topo, options.max_faces);
    if (sample.F.rows() > 0) {
      EstimateOptions whole = options;
      whole.max_faces = 0;
      MeshEstimate out = estimate(sample.V, sample.F, whole);
      out.input_mean_edge_length = L;
      return out;
    }
  }

  // Consistent orientation (a copy, only for the normals): aligning signs locally instead turns
  // heavy noise into a swirl of normals.
  Faces Fo = F;
  orient_consistently(V, Fo, topo);
  const Eigen::VectorXd A = face_areas(V, Fo);
  const FaceRing face_rings = face_ring(Fo, A, topo);
  const RowNormals M = smooth_face_normals(face_normals(V, Fo), face_rings,
                                           options.smoothing_iterations, options.smoothing_sigma);
  const VertexNeighbors adjacency = vertex_neighbors(topo);
  const Vectors frame = smooth_vertex_normals(vertex_normals(V, Fo), adjacency, kFramePasses);
  const double cos_side = std::cos(options.feature_angle_deg * kPi / 180);
  const double cos_same = std::cos(0.5 * options.feature_angle_deg * kPi / 180);

  // Per vertex: a fit over the whole 2-ring and, where the smoothed normals split the ring into
  // sides of a sharp feature, one over the side that most of the ring shares.
  struct VertexFits {
    Fit full, side;
  };
  std::vector<VertexFits> fits(static_cast<size_t>(nv));
#pragma omp parallel
  {
    std::vector<int> mark(static_cast<size_t>(nv), -1);
    std::vector<int> ring, side;
    std::vector<Eigen::RowVector3d> candidates;
    FitScratch scratch;
#pragma omp for schedule(dynamic, 256)
    for (int i = 0; i < nv; ++i) {
      const int b0 = topo.vertex_face_offsets[i], b1 = topo.vertex_face_offsets[i + 1];
      if (b0 == b1 || frame.row(i).squaredNorm() == 0) continue;
      ring.clear();
      mark[i] = i;
      const auto add_faces_of = [&](int v) {
        for (int q = topo.vertex_face_offsets[v]; q < topo.vertex_face_offsets[v + 1]; ++q)
          for (int k = 0; k < 3; ++k) {
            const int w = F(topo.vertex_faces[q], k);
            if (mark[w] != i) {
              mark[w] = i;
              ring.push_back(w);
            }
          }
      };
      add_faces_of(i);
      const size_t one_ring = ring.size();
      // Not through a vertex of very many faces (neighborhoods.h): the rings would be quadratic.
      for (size_t r = 0; r < one_ring; ++r) {
        const int v = ring[r];
        if (topo.vertex_face_offsets[v + 1] - topo.vertex_face_offsets[v] <= kMaxRingValence)
          add_faces_of(v);
      }

      VertexFits& out = fits[static_cast<size_t>(i)];
      out.full = fit_height(V, ring, V.row(i), frame.row(i), L, scratch);
      if (!out.full.ok) continue;

      candidates.clear();
      size_t best = 0;
      Eigen::RowVector3d best_normal = Eigen::RowVector3d::Zero();
      for (int q = b0; q < b1; ++q) {
        const Eigen::RowVector3d c = M.row(topo.vertex_faces[q]);
        if (c.squaredNorm() == 0) continue;
        bool seen = false;
        for (const auto& d : candidates) seen = seen || c.dot(d) > cos_same;
        if (seen) continue;
        candidates.push_back(c);
        size_t support = 0;
        for (const int j : ring) support += on_side(topo, M, j, c, cos_side);
        if (support > best) {
          best = support;
          best_normal = c;
        }
      }
      if (best < 5 || best == ring.size()) continue;
      side.clear();
      for (const int j : ring)
        if (on_side(topo, M, j, best_normal, cos_side)) side.push_back(j);
      out.side = fit_height(V, side, V.row(i), best_normal, L, scratch);
    }
  }

  // Noise deviation s (units of L) and the sides, consistently: a vertex uses its side fit when
  // the whole ring fits worse than noise of deviation s explains. Starts from the side fits
  // everywhere (the smallest s) and raises s until the choice no longer changes.
  std::vector<char> sided(static_cast<size_t>(nv), 0);
  std::vector<double> z;
  const auto collect = [&](double s, bool all_sides) {
    z.clear();
    for (int i = 0; i < nv; ++i) {
      const VertexFits& f = fits[static_cast<size_t>(i)];
      if (!f.full.ok) continue;
      const bool use_side = f.side.ok && f.side.var < f.full.var &&
                            (all_sides || f.full.var > kFeatureVariance * s * s);
      sided[static_cast<size_t>(i)] = use_side;
      z.push_back(use_side ? f.side.z : f.full.z);
    }
  };
  collect(0, true);
  if (z.empty())
    throw InvalidMeshError("estimate: no vertex has five neighbours to fit (mesh too small)");
  double s = robust_scale(z);
  for (int it = 0; it < 50; ++it) {
    collect(s, false);
    const double next = robust_scale(z);
    const bool done = next == s;
    s = next;
    if (done) break;
  }
  // s counts detail finer than the 2-ring as noise; `detail` scales it to the noise alone (1 where
  // the residual does not grow with the neighbourhood). The trimming and the kurtosis below use s
  // itself: they describe the residuals' shape, not the noise's level.
  const double ratio = s > 0 ? detail_ratio(V, topo, adjacency, frame, M, cos_side, L) : 1.0;
  const double detail = std::sqrt(
      std::clamp((kDetailGrowth - ratio) / (kDetailGrowth - 1 - kRatioTolerance), 0.0, 1.0));

  // Share of tangential noise: the excess kurtosis of the residuals against that of pure
  // random-direction noise (whose tangential deviation equals its normal one). Gaussian noise
  // along the normals has none; features, detail and fits that fail where the noise exceeds the
  // local edge length add some (up to 0.8 at level 0.8), hence the margin.
  // The same pass sums every sample's square, outliers kept, for the impulsive-noise fields.
  double tangential = 0, tails = 0, all2 = 0;
  long long n = 0;  // samples within kTrim deviations
  if (s > 0) {
    double m2 = 0, m4 = 0, expected = 0;
    size_t k = 0;
    for (int i = 0; i < nv; ++i) {
      const VertexFits& f = fits[static_cast<size_t>(i)];
      if (!f.full.ok) continue;
      const double x = z[k++];
      all2 += x * x;
      if (std::abs(x) >= kTrim * s) continue;
      m2 += x * x;
      m4 += x * x * x * x;
      expected += kRandomKurtosis * (sided[static_cast<size_t>(i)] ? f.side.kurtosis : f.full.kurtosis);
      ++n;
    }
    m2 /= static_cast<double>(n);
    m4 /= static_cast<double>(n);
    expected /= static_cast<double>(n);
    tails = (m4 / (m2 * m2) - 3 - kKurtosisMargin) / (expected - kKurtosisMargin);
    tangential = std::clamp(tails, 0.0, 1.0);
  }

  // Clean mean edge length: every edge projected onto the tangent planes of the frame normals
  // at its ends, keeping the longer projection (at a crease the edge along it lies in both),
  // which removes normal noise; then the lengthening by tangential noise of deviation
  // sqrt(tangential) s is inverted (l tangential_inflation(tau / l) increases with l). The side
  // fits' normals would keep more of the edges beside a crease (the frames are blurred there and
  // shorten a clean CAD mesh's edges by 2-3 %) but carry the noise at level 0.5 and above.
  double sum = 0;
  long long count = 0;
  for (int e = 0; e < topo.num_edges(); ++e) {
    const int a = topo.edges(e, 0), b = topo.edges(e, 1);
    if (a == b) continue;
    const Eigen::RowVector3d d = V.row(b) - V.row(a);
    double len = 0;
    bool any = false;
    for (const int w : {a, b}) {
      const Eigen::RowVector3d t = frame.row(w);
      if (t.squaredNorm() == 0) continue;
      len = std::max(len, (d - d.dot(t) * t).norm());
      any = true;
    }
    sum += any ? len : d.norm();
    ++count;
  }
  const double projected = sum / static_cast<double>(count);
  // Tangential noise beyond half an edge would fold most triangles (random-direction noise of
  // level 0.8 has 0.37); larger values come from a misread kurtosis and are capped.
  const double tau = std::min(std::sqrt(tangential) * detail * s * L, 0.5 * projected);
  double clean_edge = projected;
  if (tau > 0) {
    double lo = 0, hi = projected;
    for (int it = 0; it < 60; ++it) {
      const double l = 0.5 * (lo + hi);
      (l * tangential_inflation(tau / l) > projected ? hi : lo) = l;
    }
    clean_edge = 0.5 * (lo + hi);
  }

  MeshEstimate out;
  out.input_mean_edge_length = L;
  out.samples = static_cast<int>(z.size());
  out.faces_measured = static_cast<int>(F.rows());
  out.noise_std = detail * s * L;
  out.detail_ratio = ratio;
  out.detail_share = 1 - detail * detail;
  out.tangential_share = tangential;
  out.tail_ratio = tails;
  out.mean_edge_length = clean_edge;
  out.noise_level = out.noise_std / clean_edge;
  // Impulsive noise (a fraction of the vertices moved) reads as the bulk's deviation above,
  // its large moves dropped as outliers; their share and the untrimmed RMS tell it apart.
  if (s > 0) {
    const auto size = static_cast<long long>(z.size());
    out.outlier_share = static_cast<double>(size - n) / static_cast<double>(size);
    out.rms_level = detail * std::sqrt(all2 / static_cast<double>(z.size())) * L / clean_edge;
  }

  // Feature score: interior edges whose normals stay apart after more smoothing, wider with the
  // noise so that noise does not read as features: kFeaturePasses more passes at width
  // smoothing_sigma up to level 0.2, growing linearly to 1.5 x at level 0.5 and beyond.
  const double widen = 1 + 0.5 * std::clamp((out.noise_level - 0.2) / 0.3, 0.0, 1.0);
  const RowNormals Mf = smooth_face_normals(M, face_rings, kFeaturePasses,
                                            widen * options.smoothing_sigma);
  int interior = 0, sharp = 0;
  for (int e = 0; e < topo.num_edges(); ++e) {
    if (topo.edge_valence(e) != 2) continue;
    const int f = topo.edge_faces[topo.edge_face_offsets[e]];
    const int g = topo.edge_faces[topo.edge_face_offsets[e] + 1];
    if (Mf.row(f).squaredNorm() == 0 || Mf.row(g).squaredNorm() == 0) continue;
    ++interior;
    if (Mf.row(f).dot(Mf.row(g)) < cos_side) ++sharp;
  }
  out.feature_score = interior ? static_cast<double>(sharp) / interior : 0.0;
  return out;
}

}  // namespace

MeshEstimate estimate(const VerticesRef& V, const FacesRef& F, const EstimateOptions& options) {
  options.validate();
  validate_mesh(TriMeshRef{V, F});
  return estimate_checked(V, F, build_topology(F, static_cast<int>(V.rows())), options);
}

MeshEstimate estimate(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                      const EstimateOptions& options) {
  options.validate();
  validate_mesh(TriMeshRef{V, F});
  check_topology(topo, V, F, "estimate");
  return estimate_checked(V, F, topo, options);
}

bool reads_tangential_noise(const MeshEstimate& e) {
  constexpr double kShare = 0.5, kImpulsiveTails = 2.0, kMinNoise = 0.1;
  return e.samples > 0 && e.tangential_share > kShare && e.tail_ratio < kImpulsiveTails &&
         e.noise_level >= kMinNoise;
}

}  // namespace meshdenoise
