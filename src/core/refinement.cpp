// Linear refinement search (paper §V-B, Algorithm 1, Remark 2).
#include "sht_tracker/refinement.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/QR>

namespace sht {
namespace {

constexpr double kPi = 3.14159265358979323846;

double wrapAngle(double a) {
  if (!std::isfinite(a)) return a;
  a = std::remainder(a, 2.0 * kPi);  // [−π, π]
  return a <= -kPi ? a + 2.0 * kPi : a;
}

// α(0): the confidences normalised to Σα = 1; uniform when that is impossible.
Eigen::VectorXd normalisedStart(const Eigen::VectorXd& alpha0, int nl) {
  if (alpha0.size() == nl && alpha0.allFinite() && alpha0.minCoeff() >= 0.0 && alpha0.sum() > 0.0) {
    return alpha0 / alpha0.sum();
  }
  return Eigen::VectorXd::Constant(nl, 1.0 / std::max(nl, 1));
}

// The set-up of Remark 2, all in the small dimensions Nl and m: α(i+1) = F_α'β(i+1) + g_α and
// β(i+1) = F_β'α(i). `error` says why it failed (then the rest is unset).
struct ReducedOperators {
  Eigen::VectorXd g_alpha;
  Eigen::MatrixXd f_alpha, f_beta;
  std::string error;
};

ReducedOperators reducedOperators(const Eigen::MatrixXd& m, const Eigen::MatrixXd& d,
                                  double kappa, double ridge) {
  ReducedOperators op;
  const int nl = static_cast<int>(m.cols());
  const int k = static_cast<int>(d.cols());
  // G = MᵀM + ε I with ε = ridge·trace(MᵀM)/Nl: coinciding candidates make MᵀM singular.
  Eigen::MatrixXd gram = m.transpose() * m;
  const double scale = gram.trace() / nl;
  gram.diagonal().array() += ridge * (scale > 0.0 ? scale : 1.0);
  const Eigen::LDLT<Eigen::MatrixXd> gram_ldlt(gram);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(nl);  // l
  const Eigen::VectorXd ginv_l = gram_ldlt.solve(ones);    // G⁻¹l
  const double l_ginv_l = ones.dot(ginv_l);                // lᵀG⁻¹l
  if (gram_ldlt.info() != Eigen::Success || !ginv_l.allFinite() || !(l_ginv_l > 0.0) ||
      !std::isfinite(l_ginv_l)) {
    op.error = "MᵀM is singular (set refine_ridge > 0)";
    return op;
  }
  // g_α = G⁻¹l/(lᵀG⁻¹l); F_α = G⁻¹[I − l lᵀG⁻¹/(lᵀG⁻¹l)]Mᵀ = Q Mᵀ with
  // Q = G⁻¹ − G⁻¹l (G⁻¹l)ᵀ/(lᵀG⁻¹l) (G symmetric).
  op.g_alpha = ginv_l / l_ginv_l;
  const Eigen::MatrixXd ginv = gram_ldlt.solve(Eigen::MatrixXd::Identity(nl, nl));
  const Eigen::MatrixXd q = ginv - ginv_l * ginv_l.transpose() / l_ginv_l;
  // F_β = (DᵀD + κI)⁻¹Dᵀ. Applied to ŷ = Mα it is K⁻¹Cα with C = DᵀM, so the reduced
  // F_β' = K⁻¹C (m×Nl); F_α applied to ŷ = Dβ is QCᵀβ, the reduced F_α' = QCᵀ (Nl×m).
  // (With an orthonormal PCA basis DᵀD = I; it is formed anyway, it costs only d·m².)
  op.f_beta.resize(k, nl);
  op.f_alpha.resize(nl, k);
  if (k > 0) {
    const Eigen::MatrixXd c = d.transpose() * m;  // C = DᵀM
    Eigen::MatrixXd kmat = d.transpose() * d;
    kmat.diagonal().array() += kappa;
    const Eigen::LDLT<Eigen::MatrixXd> k_ldlt(kmat);
    op.f_beta = k_ldlt.solve(c);
    if (k_ldlt.info() != Eigen::Success || !op.f_beta.allFinite()) {
      // DᵀD singular with κ = 0 (dependent atoms): the rank-revealing QR gives a solution.
      op.f_beta = kmat.colPivHouseholderQr().solve(c);
    }
    op.f_alpha = q * c.transpose();
    if (!op.f_beta.allFinite() || !op.f_alpha.allFinite()) {
      op.error = "refinement set-up not finite";
    }
  }
  return op;
}

// Algorithm 1 from α(0) = `start`: until ‖α(i+1) − α(i)‖∞ < tolerance or max_iterations.
struct Iterate {
  Eigen::VectorXd alpha, beta;
  int iterations = 0;
  bool converged = false;
};

Iterate iterate(const ReducedOperators& op, const Eigen::VectorXd& start, int max_iterations,
                double tolerance) {
  Iterate out;
  out.alpha = start;
  out.beta = Eigen::VectorXd::Zero(op.f_beta.rows());
  while (out.iterations < max_iterations) {
    // β(i+1) = F_β ŷ with ŷ = Mα(i), then α(i+1) = F_α ŷ + g_α with ŷ = Dβ(i+1).
    out.beta = op.f_beta * out.alpha;
    const Eigen::VectorXd next = op.f_alpha * out.beta + op.g_alpha;
    ++out.iterations;
    const double change = (next - out.alpha).lpNorm<Eigen::Infinity>();
    out.alpha = next;
    if (!std::isfinite(change)) break;
    if (change < tolerance) {
      out.converged = true;
      break;
    }
  }
  return out;
}

}  // namespace

RefinementResult refineCombination(const Eigen::MatrixXd& m, const Eigen::MatrixXd& d,
                                   const Eigen::VectorXd& alpha0, const Params& params) {
  RefinementResult result;
  const int nl = static_cast<int>(m.cols());
  if (nl == 0) {
    result.error = "no candidate (M has 0 columns)";
    result.source = "alpha0";
    return result;
  }
  const Eigen::VectorXd start = normalisedStart(alpha0, nl);
  auto fail = [&](const std::string& why) {
    result.alpha = start;
    result.alpha_raw = start;
    result.beta.resize(0);
    result.source = "alpha0";
    result.error = why;
    return result;
  };
  if (d.rows() != m.rows() && d.cols() > 0) {
    std::ostringstream os;
    os << "dictionary has " << d.rows() << " rows, the candidates " << m.rows();
    return fail(os.str());
  }
  if (!m.allFinite() || !d.allFinite()) return fail("non-finite value in M or D");
  const ReducedOperators op = reducedOperators(m, d, std::max(0.0, params.refine_kappa),
                                               std::max(0.0, params.refine_ridge));
  if (!op.error.empty()) return fail(op.error);
  const Iterate it = iterate(op, start, std::max(1, params.refine_max_iterations),
                             std::max(0.0, params.refine_tolerance));
  result.iterations = it.iterations;
  result.converged = it.converged;
  if (!it.alpha.allFinite()) return fail("refinement iteration diverged");
  result.alpha_raw = it.alpha;
  result.beta = it.beta;

  // α* = max(α(n), 0) renormalised. Every α(i) sums to 1 by construction (lᵀQ = 0, lᵀg_α = 1),
  // so some entry is positive; the fallbacks below only catch a numerically broken solve.
  const Eigen::VectorXd clipped = it.alpha.cwiseMax(0.0);
  const double total = clipped.sum();
  if (total > 0.0 && std::isfinite(total)) {
    result.alpha = clipped / total;
    result.source = "solved";
  } else if (alpha0.size() == nl && alpha0.allFinite() && alpha0.minCoeff() >= 0.0 &&
             alpha0.sum() > 0.0) {
    result.alpha = start;
    result.source = "alpha0";
  } else {
    result.alpha = Eigen::VectorXd::Zero(nl);
    result.alpha(0) = 1.0;
    result.source = "best";
  }
  return result;
}

std::vector<int> unoccludedRows(const Eigen::MatrixXf& occlusion, double tau, int min_rows) {
  std::vector<int> rows;
  if (!(tau > 0.0) || !std::isfinite(tau) || occlusion.cols() == 0) return rows;
  const float t = static_cast<float>(tau);
  for (int r = 0; r < occlusion.rows(); ++r) {
    // NaN compares false: a row with a non-finite estimate is dropped like an occluded one.
    bool clear = true;
    for (int c = 0; c < occlusion.cols() && clear; ++c) clear = std::fabs(occlusion(r, c)) < t;
    if (clear) rows.push_back(r);
  }
  if (static_cast<int>(rows.size()) < min_rows) rows.clear();
  return rows;
}

AffineState combineStates(const std::vector<AffineState>& states, const Eigen::VectorXd& alpha) {
  if (states.empty()) return AffineState();
  const int n = static_cast<int>(states.size());
  if (alpha.size() != n) return states.front();
  Eigen::VectorXd w = alpha;
  const double total = w.sum();
  if (!w.allFinite() || !(std::abs(total) > 0.0)) {
    w.setConstant(1.0 / n);
  } else {
    w /= total;
  }
  const AffineState& ref = states.front();
  AffineState out;
  out.cx = out.cy = out.scale = out.aspect = 0.0;
  double rotation_offset = 0.0, skew_offset = 0.0;
  for (int i = 0; i < n; ++i) {
    const AffineState& s = states[static_cast<size_t>(i)];
    const double a = w(i);  // x̂ = Σ α_i x_i
    out.cx += a * s.cx;
    out.cy += a * s.cy;
    out.scale += a * s.scale;
    out.aspect += a * s.aspect;
    rotation_offset += a * wrapAngle(s.rotation - ref.rotation);
    skew_offset += a * wrapAngle(s.skew - ref.skew);
  }
  out.rotation = wrapAngle(ref.rotation + rotation_offset);
  out.skew = ref.skew + skew_offset;
  return out;
}

}  // namespace sht
