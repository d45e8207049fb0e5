// PLACEHOLDER: replaced by the real implementation (issue 4).
#include "sht_tracker/refinement.hpp"
namespace sht {
RefinementResult refineCombination(const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::VectorXd& alpha0, const Params&) {
  RefinementResult r; r.alpha = alpha0 / alpha0.sum(); r.alpha_raw = r.alpha; return r;
}
AffineState combineStates(const std::vector<AffineState>& states, const Eigen::VectorXd& alpha) {
  AffineState out{}; out.scale = 0; out.aspect = 0;
  for (size_t i = 0; i < states.size(); ++i) {
    const double a = alpha(static_cast<int>(i));
    out.cx += a * states[i].cx; out.cy += a * states[i].cy; out.rotation += a * states[i].rotation;
    out.scale += a * states[i].scale; out.aspect += a * states[i].aspect; out.skew += a * states[i].skew;
  }
  return out;
}
}  // namespace sht
