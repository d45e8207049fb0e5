// Incremental PCA with mean update and forgetting factor (Ross et al., IJCV 2008, "sklm").
#pragma once

#include <Eigen/Core>

namespace sht {

/// Subspace U (d×k, orthonormal), singular values σ (k) and mean μ (d) of the data seen so far,
/// updated batch by batch without storing the data.
class IncrementalPca {
 public:
  IncrementalPca() = default;
  /// Starts over with mean = `mean`, no basis, and `initial_count` effective samples.
  void reset(const Eigen::VectorXd& mean, double initial_count = 1.0);

  /// Adds a batch (d×m). `forgetting` (ff ≤ 1) down-weights the old data; at most `max_basis`
  /// vectors are kept and singular values below `tiny · σ_max` are dropped.
  void update(const Eigen::MatrixXd& batch, double forgetting, int max_basis,
              double tiny = 1e-6);

  const Eigen::MatrixXd& basis() const { return basis_; }
  const Eigen::VectorXd& singularValues() const { return sigma_; }
  const Eigen::VectorXd& mean() const { return mean_; }
  double count() const { return count_; }
  int dimension() const { return static_cast<int>(mean_.size()); }
  int rank() const { return static_cast<int>(basis_.cols()); }

 private:
  Eigen::MatrixXd basis_;
  Eigen::VectorXd sigma_;
  Eigen::VectorXd mean_;
  double count_ = 0.0;
};

}  // namespace sht
