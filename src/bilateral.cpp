// Bilateral normal filtering of Zheng et al. 2011 (docs/methods/bnf-local.md, bnf-global.md): the local iterative
// filter and the global model solved once. Both use the same neighbourhoods (face_vertex_rings)
// and the same weights A_j Wc(|c_i - c_j|) Ws(|n_i - n_j|).
#include "meshdenoise/bilateral.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "huge_pages.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/neighborhoods.h"
#include "reorder.h"
#include "thread_budget.h"
#include "timer.h"

namespace meshdenoise {
namespace {

using Vec3 = Eigen::Vector3d;

std::vector<Vec3> rows_of(const Vectors& M) {
  std::vector<Vec3> out(static_cast<size_t>(M.rows()));
  for (Eigen::Index i = 0; i < M.rows(); ++i) out[i] = M.row(i).transpose();
  return out;
}

Vectors matrix_of(const std::vector<Vec3>& rows) {
  Vectors M(static_cast<Eigen::Index>(rows.size()), 3);
  for (size_t i = 0; i < rows.size(); ++i) M.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
  return M;
}

// Fixed part of the bilateral weight for every ring entry: A_j Wc(|c_i - c_j|).
std::vector<double> spatial_weights(const VerticesRef& V, const FacesRef& F, const Topology& topo,
                                    const FaceRings& rings, double sigma_c) {
  const Vectors C = face_centroids(V, F);
  const Eigen::VectorXd A = face_areas(V, F);
  const double sc = sigma_c * mean_centroid_distance(V, F, topo);
  const double inv = 1.0 / (2.0 * sc * sc);
  const int nf = static_cast<int>(F.rows());
  std::vector<double> w;
  detail::resize_with_huge_pages(w, rings.faces.size());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < nf; ++i)
    for (int p = rings.offsets[i]; p < rings.offsets[i + 1]; ++p) {
      const int j = rings.faces[p];
      w[p] = A(j) * std::exp(-(C.row(i) - C.row(j)).squaredNorm() * inv);
    }
  return w;
}

}  // namespace

void BnfLocalOptions::validate() const { check_parameters(*this, method); }

void BnfGlobalOptions::validate() const { check_parameters(*this, method); }

NormalFilterResult bnf_local_filter_normals(const VerticesRef& V, const FacesRef& F,
                                            const Topology& topo, const BnfLocalOptions& o,
                                            const ProgressCallback& progress) {
  o.validate();
  check_topology(topo, V, F, "bnf_local_filter_normals");
  validate_mesh(TriMeshRef{V, F});  // a bad mesh fails here, named
  if (!detail::in_locality_order(V, F))
    return detail::run_reordered(V, F, [&](const Vertices& V2, const Faces& F2, const Topology& t2,
                                         const detail::MeshOrder&) {
      return bnf_local_filter_normals(V2, F2, t2, o, progress);
    });
  const int nf = static_cast<int>(F.rows());
  const FaceRings rings = face_vertex_rings(F, topo);
  const std::vector<double> spatial = spatial_weights(V, F, topo, rings, o.sigma_c);
  const Eigen::VectorXd A = face_areas(V, F);
  const double area_sum = std::max(A.sum(), 1e-300);
  const double inv_s = 1.0 / (2.0 * o.sigma_s * o.sigma_s);

  std::vector<Vec3> N = rows_of(face_normals(V, F)), next(N.size());
  NormalFilterResult result;
  detail::ThreadBudget threads;  // fewer threads while the cores are contended (same bits)
  for (int it = 0; it < o.iterations; ++it) {
#pragma omp parallel for schedule(static)
    for (int i = 0; i < nf; ++i) {
      Vec3 s = Vec3::Zero();
      for (int p = rings.offsets[i]; p < rings.offsets[i + 1]; ++p) {
        const Vec3& nj = N[rings.faces[p]];
        s += (spatial[p] * std::exp(-(N[i] - nj).squaredNorm() * inv_s)) * nj;
      }
      const double len = s.norm();
      next[i] = len > 0 ? Vec3(s / len) : N[i];
    }
    double change = 0;
    for (int i = 0; i < nf; ++i) change += A(i) * (next[i] - N[i]).squaredNorm();
    N.swap(next);
    result.iterations = it + 1;
    result.change = result.residual = change / area_sum;
    if (progress) progress({"normals", it + 1, o.iterations, result.residual});
    threads.step();
  }
  result.profile.add_count("thread drops", threads.drops());
  result.normals = matrix_of(N);
  return result;
}

namespace {

// Conjugate gradients stop at relative residual |r| <= kCgTolerance |b|. Measured against a
// 1e-13 solve on bunny-0.2 and fandisk-0.3: at 1e-5 the normals differ by about 1e-6 rad on
// average and 1e-4 rad at worst (far below any visible or metric effect), at 1e-6 by 1e-7 and
// 1e-5 rad for about 15% more iterations (about 140 on either mesh).
constexpr double kCgTolerance = 1e-5;
constexpr int kMaxCgIterations = 5000;
constexpr int kBlock = 2048;  // reduction blocks, summed in a fixed order

int block_count(int n) { return (n + kBlock - 1) / kBlock; }

// The SPD matrix of the global model, M = (1 - λ) Bᵀ D B + λ D with B = I - W and D = diag(d),
// applied without forming it (Bᵀ D B has about three times the non-zeros of W).
struct GlobalSystem {
  const FaceRings& rings;
  std::vector<double> w, wt;  // W(i,j) at ring entry (i,j), and W(j,i) at the same entry
  std::vector<double> d;      // row weights: areas over their mean, floored
  double lambda = 0;
  std::vector<Vec3> tmp;
  std::vector<double> part;

  // The CG search direction and its product: p_next = z + beta p, q = M p_next; returns
  // p_next . q. p_next is formed first, so the product gathers one vector per ring entry.
  double direction_product(const std::vector<Vec3>& z, const std::vector<Vec3>& p, double beta,
                           std::vector<Vec3>& p_next, std::vector<Vec3>& q) {
    const int nf = static_cast<int>(d.size()), blocks = block_count(nf);
    part.resize(blocks);
#pragma omp parallel
    {
#pragma omp for schedule(static)
      for (int i = 0; i < nf; ++i) p_next[i] = z[i] + beta * p[i];
#pragma omp for schedule(static)
      for (int i = 0; i < nf; ++i) {  // tmp = (1 - λ) D B p_next
        Vec3 s = p_next[i];
        for (int k = rings.offsets[i]; k < rings.offsets[i + 1]; ++k)
          s -= w[k] * p_next[rings.faces[k]];
        tmp[i] = ((1 - lambda) * d[i]) * s;
      }
#pragma omp for schedule(static)
      for (int blk = 0; blk < blocks; ++blk) {  // q = Bᵀ tmp + λ D p_next
        double sum = 0;
        for (int j = blk * kBlock; j < std::min(nf, (blk + 1) * kBlock); ++j) {
          Vec3 s = tmp[j] + (lambda * d[j]) * p_next[j];
          for (int k = rings.offsets[j]; k < rings.offsets[j + 1]; ++k)
            s -= wt[k] * tmp[rings.faces[k]];
          q[j] = s;
          sum += p_next[j].dot(s);
        }
        part[blk] = sum;
      }
    }
    double sum = 0;
    for (double v : part) sum += v;  // fixed order: the same result on any thread count
    return sum;
  }

  std::vector<double> diagonal() const {
    const int nf = static_cast<int>(d.size());
    std::vector<double> diag(d.size());
#pragma omp parallel for schedule(static)
    for (int j = 0; j < nf; ++j) {
      double s = d[j];
      for (int p = rings.offsets[j]; p < rings.offsets[j + 1]; ++p)
        s += d[rings.faces[p]] * wt[p] * wt[p];
      diag[j] = (1 - lambda) * s + lambda * d[j];
    }
    return diag;
  }
};

double dot(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += a[i].dot(b[i]);
  return s;
}

}  // namespace

NormalFilterResult bnf_global_filter_normals(const VerticesRef& V, const FacesRef& F,
                                             const Topology& topo, const BnfGlobalOptions& o,
                                             const ProgressCallback& progress) {
  o.validate();
  check_topology(topo, V, F, "bnf_global_filter_normals");
  validate_mesh(TriMeshRef{V, F});  // a bad mesh fails here, named
  if (!detail::in_locality_order(V, F))
    return detail::run_reordered(V, F, [&](const Vertices& V2, const Faces& F2, const Topology& t2,
                                         const detail::MeshOrder&) {
      return bnf_global_filter_normals(V2, F2, t2, o, progress);
    });
  detail::Timer clock;
  NormalFilterResult result;
  StageProfile& profile = result.profile;
  const int nf = static_cast<int>(F.rows());
  const FaceRings rings = face_vertex_rings(F, topo);
  profile.add_seconds("rings", clock.lap());
  const std::vector<Vec3> N0 = rows_of(face_normals(V, F));
  const Eigen::VectorXd A = face_areas(V, F);

  // Weights from the input normals, row-normalised (Zheng 2011: the model stays quadratic).
  GlobalSystem sys{rings, spatial_weights(V, F, topo, rings, o.sigma_c), {}, {}, o.lambda, {}, {}};
  const double inv_s = 1.0 / (2.0 * o.sigma_s * o.sigma_s);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < nf; ++i) {
    double sum = 0;
    for (int p = rings.offsets[i]; p < rings.offsets[i + 1]; ++p) {
      sys.w[p] *= std::exp(-(N0[i] - N0[rings.faces[p]]).squaredNorm() * inv_s);
      sum += sys.w[p];
    }
    if (sum > 0)
      for (int p = rings.offsets[i]; p < rings.offsets[i + 1]; ++p) sys.w[p] /= sum;
  }
  // Transposed values on the same (symmetric) pattern: entry (j,i) holds W(i,j).
  detail::resize_with_huge_pages(sys.wt, sys.w.size());
#pragma omp parallel for schedule(static)
  for (int j = 0; j < nf; ++j)
    for (int p = rings.offsets[j]; p < rings.offsets[j + 1]; ++p) {
      const int i = rings.faces[p];
      const int* first = rings.faces.data() + rings.offsets[i];
      const int len = rings.offsets[i + 1] - rings.offsets[i];
      // j's position in i's sorted ring: a branch-free count on short rings (a binary search's
      // branches mispredict), a binary search on long ones.
      int at = 0;
      if (len <= 32) {
        for (int x = 0; x < len; ++x) at += first[x] < j ? 1 : 0;
      } else {
        at = static_cast<int>(std::lower_bound(first, first + len, j) - first);
      }
      sys.wt[p] = (at < len && first[at] == j) ? sys.w[static_cast<size_t>(rings.offsets[i] + at)] : 0.0;
    }
  // Areas over their mean (the model is invariant to a common factor); the floor keeps the rows
  // of zero-area faces definite without changing any other face noticeably.
  const double mean_area = A.mean() > 0 ? A.mean() : 1.0;
  sys.d.resize(nf);
#pragma omp parallel for schedule(static)
  for (int i = 0; i < nf; ++i) sys.d[i] = std::max(A(i) / mean_area, 1e-8);
  detail::resize_with_huge_pages(sys.tmp, static_cast<size_t>(nf));

  // One CG on the three columns at once (I3 ⊗ M): shared step sizes keep the iterates
  // equivariant under rotations of the mesh. Jacobi preconditioner, warm start from N0.
  const std::vector<double> diag = sys.diagonal();
  profile.add_seconds("weights", clock.lap());
  // Fresh arrays of #F rows each, hinted for huge pages before their first write (huge_pages.h).
  std::vector<Vec3> b, x, r, z, p, p_next, q;
  for (std::vector<Vec3>* v : {&b, &x, &r, &z, &p_next, &q})
    detail::resize_with_huge_pages(*v, static_cast<size_t>(nf));
  detail::resize_with_huge_pages(p, static_cast<size_t>(nf), Vec3(Vec3::Zero()));
  std::copy(N0.begin(), N0.end(), x.begin());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < nf; ++i) b[i] = (o.lambda * sys.d[i]) * N0[i];
  sys.direction_product(x, p, 0.0, p_next, q);  // q = M x
#pragma omp parallel for schedule(static)
  for (int i = 0; i < nf; ++i) {
    r[i] = b[i] - q[i];
    z[i] = r[i] / diag[i];
  }
  const double b_norm2 = dot(b, b);
  double rz = dot(r, z), rr = dot(r, r), beta = 0;
  const int blocks = block_count(nf);
  std::vector<double> rz_part(blocks), rr_part(blocks);
  int cg_iterations = 0;
  detail::ThreadBudget threads;  // per CG iteration: its checks are rate-limited (window_ns)
  for (int it = 0; it < kMaxCgIterations && rr > kCgTolerance * kCgTolerance * b_norm2; ++it) {
    cg_iterations = it + 1;
    const double pq = sys.direction_product(z, p, beta, p_next, q);
    p.swap(p_next);
    if (!(pq > 0)) break;
    const double alpha = rz / pq;
#pragma omp parallel for schedule(static)
    for (int k = 0; k < blocks; ++k) {
      double a = 0, c = 0;
      for (int i = k * kBlock; i < std::min(nf, (k + 1) * kBlock); ++i) {
        x[i] += alpha * p[i];
        r[i] -= alpha * q[i];
        z[i] = r[i] / diag[i];
        a += r[i].dot(z[i]);
        c += r[i].squaredNorm();
      }
      rz_part[k] = a;
      rr_part[k] = c;
    }
    double rz_next = 0;
    rr = 0;
    for (int k = 0; k < blocks; ++k) {  // fixed order: the same result on any thread count
      rz_next += rz_part[k];
      rr += rr_part[k];
    }
    beta = rz_next / rz;
    rz = rz_next;
    if (progress) progress({"normals", it + 1, kMaxCgIterations, std::sqrt(rr / b_norm2)});
    threads.step();
  }

  profile.add_count("cg iterations", cg_iterations);
  profile.add_count("thread drops", threads.drops());
  profile.add_seconds("solve", clock.lap());
#pragma omp parallel for schedule(static)
  for (int i = 0; i < nf; ++i) {
    const double len = x[i].norm();
    x[i] = len > 0 ? Vec3(x[i] / len) : N0[i];
  }
  result.normals = matrix_of(x);
  result.iterations = 1;
  result.residual = b_norm2 > 0 ? std::sqrt(rr / b_norm2) : 0.0;
  for (int i = 0; i < nf; ++i) result.change += A(i) * (x[i] - N0[i]).squaredNorm();
  result.change /= std::max(A.sum(), 1e-300);
  return result;
}

}  // namespace meshdenoise
