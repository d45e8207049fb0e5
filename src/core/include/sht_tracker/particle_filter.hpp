// Random-walk motion model of the affine particle filter (paper §II).
#pragma once

#include <random>
#include <vector>

#include "sht_tracker/params.hpp"
#include "sht_tracker/types.hpp"

namespace sht {

/// Draws params.num_particles states x = centre + N(0, diag(σ²)); scale and aspect move
/// multiplicatively (log-normal), the others additively. The first particle is the centre
/// itself, so the previous estimate is always among the hypotheses.
std::vector<AffineState> drawParticles(const AffineState& centre, const Params& params,
                                       std::mt19937_64* rng);

/// Particles of a local search that keeps part of its hypotheses elsewhere: drawParticles
/// around `centre`, then the last round(share·N) replaced by drawParticles around `other`
/// (the first of them is `other` itself). share is clamped to [0, 1]. `origin`, when given,
/// receives for each particle 0 (drawn around centre) or 1 (around other).
std::vector<AffineState> drawParticlesAround(const AffineState& centre, const AffineState& other,
                                             double share, const Params& params,
                                             std::mt19937_64* rng, std::vector<int>* origin);

/// −log of the transition prior N(x; centre, diag(σ²)) up to a constant: ½Σ z² over the six
/// parameters (log scale and log aspect for s and a); parameters with σ = 0 are left out.
double transitionCost(const AffineState& state, const AffineState& centre, const Params& params);

/// A constant-velocity prediction of the target's centre (motion_velocity_share > 0): motion in
/// pixels, which a search sized from a small target misses when the camera pans. The velocity
/// is smoothed over the estimates' displacements and forgotten after a lost frame.
class MotionModel {
 public:
  /// Starts at rest at `state` (init).
  void reset(const AffineState& state);
  /// `state` with its centre moved by the velocity; `state` itself while the share is 0.
  AffineState predict(const AffineState& state, const Params& params) const;
  /// The frame's estimate; `lost`: its status was lost (the velocity is then reset).
  void observe(const AffineState& estimate, bool lost, const Params& params);
  double vx() const { return vx_; }
  double vy() const { return vy_; }

 private:
  bool have_last_ = false;
  double last_x_ = 0.0, last_y_ = 0.0;
  double vx_ = 0.0, vy_ = 0.0;
};

}  // namespace sht
