// Linear refinement search (paper §V-B, Algorithm 1):
// min_{α,β} ‖Mα − Dβ‖² + κ‖β‖²  s.t. Σα = 1, solved by alternating the closed forms
// β = F_β ŷ and α = F_α ŷ + g_α with F_α, F_β, g_α precomputed once (Remark 2).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "sht_tracker/params.hpp"
#include "sht_tracker/types.hpp"

namespace sht {

/// Output of refineCombination.
struct RefinementResult {
  Eigen::VectorXd alpha;      ///< α* (non-negative, sums to 1); empty when M has no column
  Eigen::VectorXd alpha_raw;  ///< α(n) before clipping (α0 normalised when the solve failed)
  Eigen::VectorXd beta;       ///< β(n) of the last iteration (PCA coefficients of ŷ)
  int iterations = 0;         ///< iterations run
  bool converged = false;     ///< ‖α(i+1) − α(i)‖∞ fell below refine_tolerance
  /// How α* was obtained: "solved", "alpha0" (every α(n) ≤ 0, or the solve failed: α0
  /// normalised) or "best" (α0 unusable too: all weight on candidate 0, the most likely one).
  std::string source;
  std::string error;  ///< why the input was rejected or the solve failed; empty if fine
};

/// Linear refinement of paper §V-B. M: d×Nl candidate patches, D: d×m dictionary (both centred
/// the same way), alpha0: initial weights α(0) (normalised inside; non-finite or all ≤ 0 gives
/// uniform weights). Uses refine_kappa (κ), refine_ridge (MᵀM += ridge·trace(MᵀM)/Nl·I, since
/// candidates can coincide), refine_max_iterations and refine_tolerance.
///
/// The iteration of Algorithm 1 is run in the small dimensions: with C = DᵀM (m×Nl),
/// F_β ŷ for ŷ = Mα equals (DᵀD + κI)⁻¹Cα and Mᵀŷ for ŷ = Dβ equals Cᵀβ, so each iteration
/// costs O(m·Nl) and the d-vector ŷ is never formed; the set-up costs O(d·Nl·(Nl + m) + d·m²).
/// After the loop, negative α are clipped to 0 and the rest renormalised; see
/// RefinementResult::source for the fallbacks. Never throws; bad input (size mismatch,
/// non-finite values) is reported in `error` and gives α0 normalised.
RefinementResult refineCombination(const Eigen::MatrixXd& m, const Eigen::MatrixXd& d,
                                   const Eigen::VectorXd& alpha0, const Params& params);

/// Rows (pixels) of an occlusion estimate e = B·a (d×Nl, one column per candidate) where no
/// candidate reaches |e| ≥ tau, in increasing order: the pixels the occlusion-aware refinement
/// keeps (Params::refine_mask_occlusion). Returns an empty list (meaning: keep every row) when
/// fewer than `min_rows` would remain or tau is not positive and finite.
std::vector<int> unoccludedRows(const Eigen::MatrixXf& occlusion, double tau, int min_rows);

/// x̂ = Σ α_i x_i in state space. α is renormalised to sum 1 (uniform if it cannot be); rotation
/// and skew are averaged as offsets from the first state's, wrapped to (−π, π], so states either
/// side of ±π average correctly (the combination is otherwise linear: fine for the small spreads
/// of the Nl best particles). Empty `states` gives a default state; an `alpha` of another size
/// gives states[0].
AffineState combineStates(const std::vector<AffineState>& states, const Eigen::VectorXd& alpha);

}  // namespace sht
