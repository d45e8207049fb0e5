// L2-RLS observation model (Xiao, Lu, Wang, TCSVT 2014): PCA basis U plus square templates B,
// ridge coding solved through the structure UᵀU = I, BᵀB = 4I, occlusion-aware update.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "sht_tracker/incremental_pca.hpp"
#include "sht_tracker/params.hpp"

namespace sht {
namespace detail {
class WorkPool;  // src/core/work_pool.hpp
}

/// Per-particle outputs of L2RlsModel::evaluate, one entry per patch column.
struct L2RlsScores {
  Eigen::VectorXf error;            ///< (‖r‖² + δc‖e‖₁) / d, r zeroed on occluded pixels
  Eigen::VectorXf reconstruction;   ///< ‖r‖² / d (e_v1 of the joint likelihood)
  Eigen::VectorXf occlusion_ratio;  ///< fraction of pixels with |e| ≥ τ_occ
  Eigen::VectorXf confidence;       ///< exp(−error / σ_L), in (0, 1]
};

/// The appearance model. Patches are T·T grey vectors in [0, 1]. Not thread-safe: one model,
/// one thread (evaluate() reuses internal scratch memory).
class L2RlsModel {
 public:
  /// Starts a model from the first target patch (mean = patch, no basis yet).
  void init(const Eigen::VectorXf& first_patch, int template_size, const Params& params);
  bool initialised() const { return dim_ > 0; }

  /// Codes every column of `patches` (d×N) and scores it. `occlusion`, when given, receives
  /// e = B·a for every pixel (d×N). `pool` (optional) codes the fixed chunks of 64 columns on
  /// its threads (each with a workspace of its own): the same chunks, so the same values, for
  /// any pool size.
  void evaluate(const Eigen::MatrixXf& patches, const Params& params, L2RlsScores* scores,
                Eigen::MatrixXf* occlusion = nullptr, detail::WorkPool* pool = nullptr) const;

  /// Adds the patch of the frame's estimate to the pending batch (occlusion-aware: unchanged
  /// below occlusion_ratio_add, occluded pixels replaced by the mean up to occlusion_ratio_skip,
  /// skipped above) and runs the incremental PCA every update_interval patches.
  /// Returns the occlusion ratio of the patch.
  double addTrackedPatch(const Eigen::VectorXf& patch, const Params& params);

  /// Direct (unstructured) solve of (DᵀD + Λ)⁻¹Dᵀ(y − μ) with D = [U, B], Λ = diag(λ on the
  /// PCA coefficients, λe on the square ones): reference for tests.
  Eigen::VectorXf solveDirect(const Eigen::VectorXf& patch, double lambda,
                              double square_lambda) const;
  /// The structured solve for one patch, returning [c; a] in the same layout as solveDirect.
  Eigen::VectorXf solveFast(const Eigen::VectorXf& patch, double lambda,
                            double square_lambda) const;

  /// The square-template matrix B (d × (T/2)²), 1 on each 2×2 block.
  Eigen::MatrixXf squareTemplates() const;

  const Eigen::MatrixXf& basis() const { return basis_; }
  const Eigen::VectorXf& mean() const { return mean_; }
  const IncrementalPca& pca() const { return pca_; }
  int templateSize() const { return side_; }
  int pendingPatches() const { return static_cast<int>(pending_.size()); }

 private:
  void refreshDictionary();
  // ((1+λ)I − WᵀW/(4+λe))⁻¹, the k×k Schur complement left after eliminating a.
  Eigen::MatrixXf schurInverse(double lambda, double square_lambda) const;
  // Block sums Bᵀ·X of the columns of X (d × N) into (T/2)² × N.
  void blockSums(const Eigen::MatrixXf& x, Eigen::MatrixXf* out) const;

  struct Workspace;
  // evaluate()'s steps on one chunk of patches: the coefficients, then the AVX-512 scores.
  void codeChunk(Workspace& w, const Eigen::MatrixXf& patches, int start, int m, float inv4,
                 const Eigen::MatrixXf& sinv, const Eigen::MatrixXf& w_scaled) const;
  int scoreLanes16(Workspace& w, int start, int m, const Params& params,
                   L2RlsScores* scores) const;

  IncrementalPca pca_;
  int side_ = 0;
  int dim_ = 0;
  int blocks_ = 0;
  Eigen::MatrixXf basis_;      // U, d×k (float copy of the PCA basis)
  Eigen::VectorXf mean_;       // μ
  Eigen::MatrixXf w_;          // W = BᵀU, blocks×k
  std::vector<Eigen::VectorXf> pending_;
  // Scratch matrices of a fixed chunk size reused from call to call: evaluate() on 600 patches
  // would otherwise allocate (and page-fault in) several MiB every frame. Not reentrant.
  struct Workspace {
    Eigen::MatrixXf centred, bty, rhs, coef_c, coef_a, recon;
    // AVX-512 residual loop: 16 patches' residuals and square coefficients, pixel-major
    // (16 × (d + blocks), column-major), and the square template of every pixel.
    Eigen::Matrix<float, 16, Eigen::Dynamic> lanes;
    std::vector<int> block_of;
  };
  mutable Workspace ws_;
  mutable std::vector<Workspace> part_ws_;  // evaluate() with a pool: parts 1, 2, ...
};

}  // namespace sht
