// Linear refinement search (paper §V-B, Algorithm 1):
// min_{α,β} ‖Mα − Dβ‖² + κ‖β‖²  s.t. Σα = 1, solved by alternating the closed forms
// β = F_β ŷ and α = F_α ŷ + g_α with F_α, F_β, g_α precomputed once (Remark 2).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "sht_tracker/params.hpp"
#include "sht_tracker/types.hpp"

namespace sht {

struct RefinementResult {
  Eigen::VectorXd alpha;     ///< α* (non-negative, sums to 1)
  Eigen::VectorXd alpha_raw; ///< α(n) before clipping
  int iterations = 0;
  bool converged = false;
};

/// M: d×Nl candidate patches, D: d×m dictionary (both centred the same way), alpha0: initial
/// weights (normalised inside). Uses refine_kappa, refine_ridge, refine_max_iterations and
/// refine_tolerance.
RefinementResult refineCombination(const Eigen::MatrixXd& m, const Eigen::MatrixXd& d,
                                   const Eigen::VectorXd& alpha0, const Params& params);

/// x̂ = Σ α_i x_i in state space.
AffineState combineStates(const std::vector<AffineState>& states, const Eigen::VectorXd& alpha);

}  // namespace sht
