// The CG of SpdSolver with the incomplete Cholesky preconditioner (src/incomplete_cholesky.h):
// exact where IC(0) has no fill to drop, the breakdown shift, agreement with a factorisation to
// the CG tolerance, and the same bits on one and two threads, and per column in any grouping, on
// both CG paths (columns over the threads below SpdSolver::kRowParallelRows rows, row-parallel
// passes from there).
#include <gtest/gtest.h>

#include <omp.h>

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "meshdenoise/errors.h"

#include "test_support.h"

#include "../src/cholmod_factor.h"
#include "../src/huge_pages.h"
#include "../src/incomplete_cholesky.h"
#include "../src/spd_solver.h"

using namespace meshdenoise;
using namespace meshdenoise::detail;
using Matrix = IncompleteCholesky::Matrix;
using Block3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

namespace {

// I + 2D grid Laplacian with diagonal couplings (9-point, mesh-like: about 9 entries a row),
// side x side rows; values vary along the rows so no two rows are alike.
Matrix grid_matrix(int side) {
  std::vector<Eigen::Triplet<double>> t;
  auto id = [side](int x, int y) { return y * side + x; };
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      double diag = 1.0 + 0.1 * std::sin(0.37 * id(x, y));
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int u = x + dx, v = y + dy;
          if ((dx == 0 && dy == 0) || u < 0 || v < 0 || u >= side || v >= side) continue;
          const int a = id(x, y), b = id(u, v);
          const double w = 0.5 + 0.25 * std::cos(0.11 * (std::min(a, b) + 3 * std::max(a, b)));
          t.emplace_back(a, b, -w);
          diag += w;
        }
      t.emplace_back(id(x, y), id(x, y), diag);
    }
  Matrix A(side * side, side * side);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

Block3 rhs(Eigen::Index n) {
  Block3 B(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) B(i, c) = std::sin(0.01 * static_cast<double>(i) * (c + 1)) + c;
  return B;
}

Matrix from_triplets(int n, const std::vector<Eigen::Triplet<double>>& t) {
  Matrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

SpdSolverOptions ichol_options(double tolerance) {
  SpdSolverOptions o;
  o.cg_tolerance = tolerance;
  o.preconditioner = CgPreconditioner::IncompleteCholesky;
  return o;
}

template <class Fn>
auto on_threads(int threads, Fn&& f) {
  test::ScopedThreads t(threads);
  return f();
}

}  // namespace

// Tridiagonal in the natural order (one part below 32768 rows): L L^T = A, exactly but for the
// single-precision storage of L.
TEST(IncompleteCholesky, ExactOnATridiagonalMatrix) {
  const int n = 50;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 2.5 + 0.01 * i);
    if (i > 0) t.emplace_back(i, i - 1, -1.0);
    if (i + 1 < n) t.emplace_back(i, i + 1, -1.0);
  }
  const Matrix A = from_triplets(n, t);
  IncompleteCholesky ic;
  ic.analyse(A);
  EXPECT_EQ(ic.factorise(A), 0.0);
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1, 2), z(n);
  const double rz = ic.solve<1>(b.data(), z.data(), false)[0];
  EXPECT_LT((A * z - b).norm(), 1e-6 * b.norm());
  EXPECT_NEAR(rz, b.dot(z), 1e-12 * std::abs(rz));
}

// Two dense rows and columns last (an arrow with a two-row head, 300 rows, one part): IC(0) has
// no fill to drop, so L L^T = A but for L's single precision. L's last row has 299 entries, past
// the one-byte pair offsets, so this takes the factorisation's wide path.
TEST(IncompleteCholesky, ExactOnAnArrowMatrixWithLongRows) {
  const int n = 300;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n - 2; ++i) {
    t.emplace_back(i, i, 4.0 + 0.01 * i);
    for (int head = n - 2; head < n; ++head) {
      const double w = -0.05 - 0.001 * ((i + head) % 7);
      t.emplace_back(i, head, w);
      t.emplace_back(head, i, w);
    }
  }
  t.emplace_back(n - 2, n - 2, 30.0);
  t.emplace_back(n - 1, n - 1, 31.0);
  t.emplace_back(n - 2, n - 1, -1.0);
  t.emplace_back(n - 1, n - 2, -1.0);
  const Matrix A = from_triplets(n, t);
  IncompleteCholesky ic;
  ic.analyse(A);
  EXPECT_EQ(ic.factorise(A), 0.0);
  Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> b(n, 2), z(n, 2);
  for (int i = 0; i < n; ++i) b.row(i) << std::sin(0.1 * i), 1.0 + std::cos(0.07 * i);
  const std::array<double, 2> rz = ic.solve<2>(b.data(), z.data(), false);
  for (int c = 0; c < 2; ++c) {
    EXPECT_LT((A * z.col(c) - b.col(c)).norm(), 1e-6 * b.col(c).norm());
    EXPECT_NEAR(rz[static_cast<size_t>(c)], b.col(c).dot(z.col(c)), 1e-12 * std::abs(rz[static_cast<size_t>(c)]));
  }
}

// An SPD matrix on which IC(0) breaks down (last pivot -5): the factorisation shifts the diagonal,
// and CG with that preconditioner still reaches its tolerance.
TEST(IncompleteCholesky, ShiftsWhenAPivotIsNotPositive) {
  Eigen::Matrix4d dense;
  dense << 3, -2, 0, 2, -2, 3, -2, 0, 0, -2, 3, -2, 2, 0, -2, 3;
  const Matrix A = dense.sparseView();
  IncompleteCholesky ic;
  ic.analyse(A);
  EXPECT_GT(ic.factorise(A), 0.0);
  SpdSolver solver(ichol_options(1e-10));
  const Eigen::Vector4d b(1, 2, 3, 4);
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  const SpdSolveReport report = solver.solve(A, b, x);
  EXPECT_FALSE(report.factorised);
  EXPECT_LT((dense * x - b).norm(), 1e-9 * b.norm());
}

// Both CG paths (160K rows: row-parallel passes; 14K rows: columns over the threads, in 8
// blocks of sums): the true residual meets the tolerance, the solution agrees with a
// factorisation to the bound that tolerance gives, fewer iterations than Jacobi, the same bits
// on one and two threads, and each column alone gives the bits it gives in the group of three.
TEST(IncompleteCholesky, ConjugateGradientsAgreeWithCholeskyAndAcrossThreads) {
  for (const int side : {400, 120}) {
    const Matrix A = grid_matrix(side);
    EXPECT_EQ(A.rows() >= SpdSolver::kRowParallelRows, side == 400);  // one case per path
    const Block3 B = rhs(A.rows());
    const double tol = 1e-8;
    auto run = [&](SpdSolverOptions o) {
      SpdSolver solver(o);
      Block3 X = Block3::Zero(A.rows(), 3);
      const SpdSolveReport report = solver.solve(A, B, X);
      EXPECT_FALSE(report.factorised);
      return std::make_pair(X, report.cg_iterations);
    };
    const auto [one, its_one] = on_threads(1, [&] { return run(ichol_options(tol)); });
    const auto [two, its_two] = on_threads(2, [&] { return run(ichol_options(tol)); });
    EXPECT_EQ(its_one, its_two);
    EXPECT_TRUE(one == two) << side;  // bitwise
    SpdSolverOptions jacobi;
    jacobi.cg_tolerance = tol;
    EXPECT_LT(2 * its_one, on_threads(1, [&] { return run(jacobi); }).second);

    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> exact(A);
    const Eigen::MatrixXd reference = exact.solve(Eigen::MatrixXd(B));
    for (int c = 0; c < 3; ++c) {
      EXPECT_LT((A * one.col(c) - B.col(c)).norm(), 1.01 * tol * B.col(c).norm());
      // |x - x*| <= |A^-1| |r|, and |A^-1| <= 1 / 0.9 (A - 0.9 I is positive semidefinite)
      EXPECT_LT((one.col(c) - reference.col(c)).norm(), 1.13 * tol * B.col(c).norm());
      SpdSolver alone(ichol_options(tol));
      Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
      const Eigen::VectorXd b = B.col(c);
      on_threads(2, [&] { return alone.solve(A, b, x); });
      EXPECT_TRUE(x == one.col(c)) << side << " column " << c;  // bitwise
    }
  }
}

// A fixed matrix (the vertex update's) whose CG misses its tolerance within the cap falls back
// to one factorisation, which then solves every later call without trying CG again; a matrix
// that is not fixed tries CG on every call.
TEST(SpdSolver, FixedMatrixKeepsItsFallbackFactorisation) {
  const Matrix A = grid_matrix(60);
  const Block3 B = rhs(A.rows());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> exact(A);
  const Eigen::MatrixXd reference = exact.solve(Eigen::MatrixXd(B));
  for (const bool fixed : {true, false}) {
    SpdSolverOptions o = ichol_options(1e-12);
    o.cg_max_iterations = 1;  // never enough: every CG falls back
    o.fixed_matrix = fixed;
    SpdSolver solver(o);
    for (int call = 0; call < 3; ++call) {
      Block3 X = Block3::Zero(A.rows(), 3);
      const SpdSolveReport report = solver.solve(A, B, X);
      EXPECT_TRUE(report.factorised);
      EXPECT_EQ(report.cg_iterations > 0, !fixed || call == 0) << fixed << " call " << call;
      EXPECT_LT((X - reference).norm(), 1e-10 * reference.norm());
    }
  }
}

// The factor behind SpdSolver's Cholesky path: exact on a small SPD matrix, refactorised with new
// values on the same pattern, and a matrix that is not positive definite is an error naming
// the system.
TEST(CholmodFactor, SolvesRefactorsAndRejectsMatricesNotPositiveDefinite) {
  Eigen::SparseMatrix<double> A(3, 3);
  const std::vector<Eigen::Triplet<double>> t{{0, 0, 4}, {0, 1, 1}, {1, 0, 1}, {1, 1, 3},
                                              {1, 2, 1}, {2, 1, 1}, {2, 2, 2}};
  A.setFromTriplets(t.begin(), t.end());
  const Eigen::Matrix3d dense = Eigen::Matrix3d(A);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Identity(3, 3);
  CholmodFactor f("test system");
  f.factorize(A);
  EXPECT_LT((dense * f.solve(B) - B).norm(), 1e-14);
  Eigen::SparseMatrix<double> A2 = 2.0 * A;
  f.factorize(A2);
  EXPECT_LT((2.0 * dense * f.solve(B) - B).norm(), 1e-14);
  // Same pattern: indefinite (a negative pivot), then singular (a zero pivot); CHOLMOD's LDL^T
  // would take both.
  Eigen::SparseMatrix<double> indefinite = A, singular = A;
  indefinite.coeffRef(2, 2) = -5;
  singular.coeffRef(0, 0) = singular.coeffRef(0, 1) = singular.coeffRef(1, 0) = 1;
  singular.coeffRef(1, 1) = 1;
  for (const Eigen::SparseMatrix<double>& bad : {indefinite, singular}) {
    try {
      f.factorize(bad);
      ADD_FAILURE() << "a matrix that is not positive definite was factorised";
    } catch (const InvalidMeshError& e) {
      EXPECT_NE(std::string(e.what()).find("test system"), std::string::npos) << e.what();
    }
  }
  f.factorize(A);  // and back
  EXPECT_LT((dense * f.solve(B) - B).norm(), 1e-14);
}

// While a SerialOpenMp lives, OpenMP's nesting limit is 0 (CHOLMOD's own regions on one thread);
// nested and overlapping guards on several threads restore the caller's limit once, after the
// last; a factorisation leaves the limit as it found it.
TEST(CholmodFactor, SerialOpenMpHoldsTheNestingLimitAtZeroAndRestoresIt) {
  const int before = omp_get_max_active_levels();
  omp_set_max_active_levels(3);
  {
    const SerialOpenMp outer;
    EXPECT_EQ(omp_get_max_active_levels(), 0);
    int team = 0;
#pragma omp parallel num_threads(2)
    {
#pragma omp atomic
      ++team;
    }
    EXPECT_EQ(team, 1);
    {
      const SerialOpenMp inner;
      EXPECT_EQ(omp_get_max_active_levels(), 0);
    }
    EXPECT_EQ(omp_get_max_active_levels(), 0);
  }
  EXPECT_EQ(omp_get_max_active_levels(), 3);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([] {
      for (int k = 0; k < 200; ++k) const SerialOpenMp guard;
    });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(omp_get_max_active_levels(), 3);
  Eigen::SparseMatrix<double> A = grid_matrix(40);
  CholmodFactor f("test system");
  f.factorize(A);
  EXPECT_EQ(omp_get_max_active_levels(), 3);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Ones(A.rows(), 1);
  EXPECT_LT((A * f.solve(B) - B).norm(), 1e-10 * B.norm());
  omp_set_max_active_levels(before);
}

// From kParallelSolveRows rows on more than one thread, solves run on subtrees of the
// elimination tree side by side (src/ldl_solve.h): the bits of cholmod_solve on one thread, for
// 1 to 3 columns, both factor paths, a forest (two unconnected blocks) and 2 to 4 threads.
TEST(CholmodFactor, SubtreeSolvesGiveTheBitsOfOneThread) {
  auto block_diagonal = [](const Matrix& a, const Matrix& b) {
    std::vector<Eigen::Triplet<double>> t;
    for (int k = 0; k < a.outerSize(); ++k)
      for (Matrix::InnerIterator it(a, k); it; ++it) t.emplace_back(it.row(), it.col(), it.value());
    for (int k = 0; k < b.outerSize(); ++k)
      for (Matrix::InnerIterator it(b, k); it; ++it)
        t.emplace_back(a.rows() + it.row(), a.cols() + it.col(), 2 * it.value());
    Eigen::SparseMatrix<double> M(a.rows() + b.rows(), a.cols() + b.cols());
    M.setFromTriplets(t.begin(), t.end());
    return M;
  };
  const std::vector<Eigen::SparseMatrix<double>> systems{
      Eigen::SparseMatrix<double>(grid_matrix(320)), block_diagonal(grid_matrix(230), grid_matrix(224)),
      Eigen::SparseMatrix<double>(grid_matrix(450))};
  ASSERT_LT(systems[0].rows(), CholmodFactor::kLargeRows);
  ASSERT_GE(systems[0].rows(), CholmodFactor::kParallelSolveRows);
  ASSERT_GE(systems[2].rows(), CholmodFactor::kLargeRows);
  for (const Eigen::SparseMatrix<double>& A : systems) {
    CholmodFactor f("test system");
    f.factorize(A);
    const Eigen::MatrixXd B = Eigen::MatrixXd(rhs(A.rows()));
    for (int nc = 1; nc <= 3; ++nc) {
      const Eigen::MatrixXd Bc = B.leftCols(nc);
      const Eigen::MatrixXd one = on_threads(1, [&] { return f.solve(Bc); });
      ASSERT_EQ(f.last_solve_parts(), 1);
      EXPECT_LT((A * one - Bc).norm(), 1e-8 * Bc.norm());
      for (int threads = 2; threads <= 4; ++threads) {
        const Eigen::MatrixXd many = on_threads(threads, [&] { return f.solve(Bc); });
        EXPECT_GE(f.last_solve_parts(), 2) << A.rows() << " rows, " << threads << " threads";
        EXPECT_TRUE(many == one) << A.rows() << " rows, " << nc << " columns, " << threads
                                 << " threads";  // bitwise
      }
    }
    const Eigen::MatrixXd one = on_threads(1, [&] { return f.solve(B); });
    const Block3 rows = on_threads(2, [&] {
      Block3 X(A.rows(), 3);
      f.solve(B, X);
      return X;
    });
    EXPECT_GE(f.last_solve_parts(), 2);
    EXPECT_TRUE(Eigen::MatrixXd(rows) == one) << A.rows();
  }
}

// The vertex update's solve straight into its n x 3 row-major positions gives the bits of the
// column-major solve, on both factor paths (below and from kLargeRows rows).
TEST(CholmodFactor, SolveIntoRowsEqualsTheColumnMajorSolve) {
  for (int side : {20, 450}) {
    const Eigen::SparseMatrix<double> A = Eigen::SparseMatrix<double>(grid_matrix(side));
    ASSERT_EQ(side == 450, A.rows() >= CholmodFactor::kLargeRows);
    Eigen::MatrixXd B(A.rows(), 3);
    for (Eigen::Index i = 0; i < B.rows(); ++i)
      B.row(i) << std::sin(0.1 * static_cast<double>(i)), 1.0,
          std::cos(0.3 * static_cast<double>(i));
    CholmodFactor f("test system");
    f.factorize(A);
    const Eigen::MatrixXd X = f.solve(B);
    Block3 rows(A.rows(), 3);
    f.solve(B, rows);
    EXPECT_TRUE(Eigen::MatrixXd(rows) == X) << side;  // bitwise
    EXPECT_LT((A * X - B).norm(), 1e-8 * B.norm()) << side;
    Block3 wrong(A.rows() + 1, 3);
    EXPECT_THROW(f.solve(B, wrong), std::logic_error);
  }
}

namespace {

// The VmFlags line of the mapping that holds p, from /proc/self/smaps ("" where there is none).
std::string vm_flags_at(const void* p) {
  std::ifstream smaps("/proc/self/smaps");
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  bool inside = false;
  for (std::string line; std::getline(smaps, line);) {
    unsigned long lo = 0, hi = 0;
    if (std::sscanf(line.c_str(), "%lx-%lx ", &lo, &hi) == 2) inside = lo <= a && a < hi;
    else if (inside && line.rfind("VmFlags:", 0) == 0) return line;
  }
  return "";
}

}  // namespace

// The huge-page hint changes nothing but speed: resize_with_huge_pages is resize (value-
// initialised, earlier contents kept when it fits), any range is accepted, and where the kernel
// has transparent huge pages the whole 2 MiB pages inside a hinted range are marked for them
// ("hg" in the mapping's VmFlags).
TEST(HugePages, HintMarksTheWholePagesAndResizeKeepsVectorSemantics) {
  std::vector<double> v;
  resize_with_huge_pages(v, size_t{3} << 20);  // 24 MiB: fresh storage, hinted
  ASSERT_EQ(v.size(), size_t{3} << 20);
  EXPECT_TRUE(std::all_of(v.begin(), v.end(), [](double x) { return x == 0.0; }));
  constexpr std::uintptr_t kPage = std::uintptr_t{1} << 21;
  const auto first = (reinterpret_cast<std::uintptr_t>(v.data()) + kPage - 1) & ~(kPage - 1);
  if (std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled"))
    EXPECT_NE(vm_flags_at(reinterpret_cast<const void*>(first)).find(" hg"), std::string::npos)
        << vm_flags_at(reinterpret_cast<const void*>(first));
  v[5] = 7.0;
  resize_with_huge_pages(v, 10);  // fits: a plain resize
  EXPECT_EQ(v.size(), 10u);
  EXPECT_EQ(v[5], 7.0);
  std::vector<int> w(1000, 4);
  resize_with_huge_pages(w, 2000);  // grows: fresh storage, contents not kept (documented)
  EXPECT_EQ(w.size(), 2000u);
  std::vector<char> raw(size_t{9} << 20, 1);
  advise_huge_pages(raw.data() + 1, (size_t{5} << 20) + 3);  // unaligned, 5 MiB: rounded inward
  EXPECT_TRUE(std::all_of(raw.begin(), raw.end(), [](char c) { return c == 1; }));
  advise_huge_pages(nullptr, 0);
  advise_huge_pages(w.data(), w.size() * sizeof(int));  // below 4 MiB: left alone
}
