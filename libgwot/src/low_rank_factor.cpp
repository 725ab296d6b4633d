// The exact low-rank factorisation of low_rank_factor.hpp: a randomized range finder, an SVD
// of the small projected matrix, and a residual test. Its own file, instantiated once for
// double: Eigen's QR and SVD are most of what the GW objective costs to compile.
#include "low_rank_factor.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <random>

namespace gwot::detail {

namespace {

// ||A - U V^T||_F^2, a block of rows at a time (no n x m temporary).
double residual2(const MatrixCRef<double>& A, const Matrix<double>& U, const Matrix<double>& V) {
  const Index n = A.rows(), blk = 64;
  double s = 0;
  Matrix<double> R;
  for (Index i = 0; i < n; i += blk) {
    const Index c = std::min(blk, n - i);
    R.noalias() = U.middleRows(i, c) * V.transpose();
    R -= A.middleRows(i, c);
    s += R.squaredNorm();
  }
  return s;
}

}  // namespace

LowRankFactor low_rank_factor(const MatrixCRef<double>& A, double tol) {
  LowRankFactor f;
  const Index n = A.rows();
  const Index k = std::min<Index>(24, n / 8);
  if (k < 4 || n > 8192 || A.cols() != n) return f;
  std::mt19937 rng(12345);
  std::normal_distribution<double> N(0.0, 1.0);
  Matrix<double> Omega(n, k);
  for (Index i = 0; i < Omega.rows(); ++i)
    for (Index j = 0; j < k; ++j) Omega(i, j) = N(rng);
  const Matrix<double> Y = A * Omega;
  Eigen::HouseholderQR<Matrix<double>> qr(Y);
  const Matrix<double> Q = qr.householderQ() * Matrix<double>::Identity(n, k);
  const Matrix<double> B = Q.transpose() * A;  // k x n
  const double norm2 = A.squaredNorm(), tol2 = tol * tol * norm2;
  // The range finder's k columns overshoot the rank (squared distances in R^d: d + 2), and
  // every product costs O(n m k): keep only the directions of B = W diag(sigma) P^T whose
  // discarded tail stays far below the tolerance; the residual test decides.
  Eigen::JacobiSVD<Matrix<double>> svd(B.transpose(), Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sig = svd.singularValues();
  Index r = sig.size();
  double tail2 = 0;
  while (r > 1 && tail2 + sig[r - 1] * sig[r - 1] <= 1e-2 * tol2) {
    tail2 += sig[r - 1] * sig[r - 1];
    --r;
  }
  f.U = Q * (svd.matrixV().leftCols(r) * sig.head(r).asDiagonal());
  f.V = svd.matrixU().leftCols(r);
  if (residual2(A, f.U, f.V) <= tol2) {
    f.ok = true;
  } else if (r < k && residual2(A, Q, B.transpose()) <= tol2) {
    f.U = Q;
    f.V = B.transpose();
    f.ok = true;
  }
  return f;
}

}  // namespace gwot::detail
