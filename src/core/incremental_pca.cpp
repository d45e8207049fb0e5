#include "sht_tracker/incremental_pca.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/QR>
#include <Eigen/SVD>

namespace sht {

void IncrementalPca::reset(const Eigen::VectorXd& mean, double initial_count) {
  mean_ = mean;
  basis_.resize(mean.size(), 0);
  sigma_.resize(0);
  count_ = initial_count;
}

void IncrementalPca::update(const Eigen::MatrixXd& batch, double forgetting, int max_basis,
                            double tiny) {
  const int d = static_cast<int>(batch.rows());
  const int m = static_cast<int>(batch.cols());
  if (m == 0) return;
  if (mean_.size() != d) reset(Eigen::VectorXd::Zero(d), 0.0);
  const int k = rank();

  // Centre the batch on its own mean and append the mean-shift column (Ross et al., eq. in §3.4):
  // sqrt(n·m/(n+m))·(μ_old − μ_batch) carries the change of mean into the subspace.
  const Eigen::VectorXd batch_mean = batch.rowwise().mean();
  const double n_old = count_;
  Eigen::MatrixXd data(d, m + 1);
  data.leftCols(m) = batch.colwise() - batch_mean;
  data.col(m) = std::sqrt(n_old * m / (n_old + m)) * (mean_ - batch_mean);
  const int cols = (n_old > 0.0) ? m + 1 : m;
  const Eigen::MatrixXd centred = data.leftCols(cols);

  const double n_new = m + forgetting * n_old;
  mean_ = (forgetting * n_old * mean_ + m * batch_mean) / n_new;
  count_ = n_new;

  // Component of the new data outside the current subspace, and its orthonormal basis.
  const Eigen::MatrixXd z = basis_.transpose() * centred;            // k × cols
  const Eigen::MatrixXd outside = centred - basis_ * z;              // d × cols
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(outside);
  const Eigen::MatrixXd q_new = qr.householderQ() * Eigen::MatrixXd::Identity(d, cols);

  // R = [ff·diag(σ)  Z ; 0  Q_newᵀ·outside];  [U Q_new]·R reproduces [ff·UΣ, centred].
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(k + cols, k + cols);
  if (k > 0) {
    r.topLeftCorner(k, k) = (forgetting * sigma_).asDiagonal();
    r.topRightCorner(k, cols) = z;
  }
  r.bottomRightCorner(cols, cols) = q_new.transpose() * outside;

  Eigen::BDCSVD<Eigen::MatrixXd> svd(r, Eigen::ComputeThinU);
  const Eigen::VectorXd s = svd.singularValues();
  const double s_max = s.size() > 0 ? s(0) : 0.0;
  int keep = 0;
  while (keep < s.size() && keep < max_basis && s(keep) > tiny * s_max && s(keep) > 0.0) ++keep;

  Eigen::MatrixXd q(d, k + cols);
  q.leftCols(k) = basis_;
  q.rightCols(cols) = q_new;
  basis_ = q * svd.matrixU().leftCols(keep);
  sigma_ = s.head(keep);
}

}  // namespace sht
