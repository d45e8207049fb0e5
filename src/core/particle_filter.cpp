#include "sht_tracker/particle_filter.hpp"

#include <algorithm>
#include <cmath>

namespace sht {

std::vector<AffineState> drawParticles(const AffineState& centre, const Params& params,
                                       std::mt19937_64* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<AffineState> particles(static_cast<size_t>(params.num_particles), centre);
  for (size_t i = 1; i < particles.size(); ++i) {
    AffineState& p = particles[i];
    p.cx += params.sigma_x * normal(*rng);
    p.cy += params.sigma_y * normal(*rng);
    p.rotation += params.sigma_rotation * normal(*rng);
    p.scale *= std::exp(params.effectiveSigmaScale() * normal(*rng));
    p.aspect *= std::exp(params.sigma_aspect * normal(*rng));
    p.skew += params.sigma_skew * normal(*rng);
  }
  return particles;
}

std::vector<AffineState> drawParticlesAround(const AffineState& centre, const AffineState& other,
                                             double share, const Params& params,
                                             std::mt19937_64* rng, std::vector<int>* origin) {
  std::vector<AffineState> particles = drawParticles(centre, params, rng);
  const double s = std::isfinite(share) ? std::min(std::max(share, 0.0), 1.0) : 0.0;
  const size_t keep = static_cast<size_t>(std::lround(s * static_cast<double>(particles.size())));
  const size_t first = particles.size() - keep;
  if (origin) origin->assign(particles.size(), 0);
  if (keep == 0) return particles;
  const std::vector<AffineState> around = drawParticles(other, params, rng);
  for (size_t i = first; i < particles.size(); ++i) {
    particles[i] = around[i - first];
    if (origin) (*origin)[i] = 1;
  }
  return particles;
}

double transitionCost(const AffineState& x, const AffineState& c, const Params& p) {
  double cost = 0.0;
  auto add = [&cost](double diff, double sigma) {
    if (sigma > 0.0) cost += 0.5 * (diff / sigma) * (diff / sigma);
  };
  add(x.cx - c.cx, p.sigma_x);
  add(x.cy - c.cy, p.sigma_y);
  add(x.rotation - c.rotation, p.sigma_rotation);
  add(std::log(x.scale / c.scale), p.effectiveSigmaScale());
  add(std::log(x.aspect / c.aspect), p.sigma_aspect);
  add(x.skew - c.skew, p.sigma_skew);
  return cost;
}

void MotionModel::reset(const AffineState& state) {
  have_last_ = true;
  last_x_ = state.cx;
  last_y_ = state.cy;
  vx_ = vy_ = 0.0;
}

AffineState MotionModel::predict(const AffineState& state, const Params& params) const {
  if (!(params.motion_velocity_share > 0.0)) return state;
  AffineState out = state;
  out.cx += vx_;
  out.cy += vy_;
  return out;
}

void MotionModel::observe(const AffineState& estimate, bool lost, const Params& params) {
  const double share = params.motion_velocity_share;
  if (lost || !have_last_ || !std::isfinite(estimate.cx) || !std::isfinite(estimate.cy)) {
    vx_ = vy_ = 0.0;
  } else {
    vx_ = share * (estimate.cx - last_x_) + (1.0 - share) * vx_;
    vy_ = share * (estimate.cy - last_y_) + (1.0 - share) * vy_;
  }
  have_last_ = true;
  last_x_ = estimate.cx;
  last_y_ = estimate.cy;
}

}  // namespace sht
