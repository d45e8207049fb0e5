#include "sht_tracker/tracker.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "sht_tracker/particle_filter.hpp"
#include "sht_tracker/refinement.hpp"
#include "sht_tracker/warp.hpp"
#include "stage_timer.hpp"

namespace sht {
namespace {

using detail::StageTimer;

bool finiteState(const AffineState& s) {
  return std::isfinite(s.cx) && std::isfinite(s.cy) && std::isfinite(s.rotation) &&
         std::isfinite(s.scale) && std::isfinite(s.aspect) && std::isfinite(s.skew);
}

bool finiteBox(const cv::Rect2d& b) {
  return std::isfinite(b.x) && std::isfinite(b.y) && std::isfinite(b.width) &&
         std::isfinite(b.height);
}

// Indices of the `count` smallest values, smallest first (ties by index: deterministic).
std::vector<int> smallestIndices(const Eigen::VectorXf& values, int count) {
  std::vector<int> idx(static_cast<size_t>(values.size()));
  std::iota(idx.begin(), idx.end(), 0);
  count = std::min<int>(count, static_cast<int>(idx.size()));
  std::partial_sort(idx.begin(), idx.begin() + count, idx.end(), [&](int a, int b) {
    return values(a) < values(b) || (values(a) == values(b) && a < b);
  });
  idx.resize(static_cast<size_t>(count));
  return idx;
}

// The scale filter works on a state's axis-aligned box: its centre and its size.
struct CentreSize {
  cv::Point2d centre;
  cv::Size2d size;
};
CentreSize centreSize(const AffineState& s, int template_size) {
  return {cv::Point2d(s.cx, s.cy), stateBox(s, template_size).size()};
}

// The checks and conversions of every accepted frame (Tracker::prepareFrame, confidenceAt).
bool convertFrame(const cv::Mat& image, detail::ConvertedFrame* out, std::string* error) {
  // dims first: a 3-D Mat has rows = cols = -1 and would otherwise read as "empty".
  if (image.dims > 2) {
    *error = "image has " + std::to_string(image.dims) + " dimensions, expected 2";
    return false;
  }
  if (image.empty() || image.rows <= 0 || image.cols <= 0) {
    *error = "empty image";
    return false;
  }
  if (image.rows < 8 || image.cols < 8 || image.rows > 16384 || image.cols > 16384) {
    std::ostringstream os;
    os << "image size " << image.cols << "x" << image.rows
       << " is outside the supported range 8x8 .. 16384x16384";
    *error = os.str();
    return false;
  }
  const int depth = image.depth();
  const int channels = image.channels();
  if (depth != CV_8U && depth != CV_16U) {
    static const char* const kDepthNames[] = {"8U", "8S", "16U", "16S", "32S", "32F", "64F", "16F"};
    *error = std::string("image depth ") + (depth >= 0 && depth < 8 ? kDepthNames[depth] : "?") +
             " is not supported (8-bit or 16-bit: 8U or 16U)";
    return false;
  }
  if (channels != 1 && channels != 3 && channels != 4) {
    *error = "image has " + std::to_string(channels) + " channels, expected 1, 3 or 4";
    return false;
  }
  cv::Mat eight;
  if (depth == CV_16U) {
    image.convertTo(eight, CV_8U, 1.0 / 257.0);  // a buffer of its own, not a view
  } else {
    eight = image;
  }
  out->colour = channels != 1;
  // grey8 or bgr may still be a view of the caller's previous frame (assigned below without a
  // copy): released before anything is written into them, so that a grey frame after a colour
  // one (or the reverse) of the same size does not overwrite the caller's earlier image.
  if (channels == 1) {
    if (out->bgr_is_view) out->bgr.release();
    out->bgr_is_view = false;
    out->grey8 = eight;
    out->grey8_is_view = true;
    cv::cvtColor(eight, out->bgr, cv::COLOR_GRAY2BGR);
    eight.convertTo(out->grey, CV_32F, 1.0 / 255.0);
  } else {
    if (out->grey8_is_view) out->grey8.release();
    out->grey8_is_view = false;
    if (channels == 4) {
      if (out->bgr_is_view) out->bgr.release();
      out->bgr_is_view = false;
      cv::cvtColor(eight, out->bgr, cv::COLOR_BGRA2BGR);
    } else {
      out->bgr = eight;
      out->bgr_is_view = true;
    }
    cv::cvtColor(out->bgr, out->grey8, cv::COLOR_BGR2GRAY);
    out->grey8.convertTo(out->grey, CV_32F, 1.0 / 255.0);
  }
  return true;
}

}  // namespace

Tracker::Tracker(const Params& params) : active_(params), pending_(params) {
  rng_.seed(static_cast<uint64_t>(active_.seed));
}

bool Tracker::setParams(const Params& params, std::string* error) {
  const std::vector<std::string> errors = params.validate();
  if (!errors.empty()) {
    if (error) {
      std::ostringstream os;
      for (size_t i = 0; i < errors.size(); ++i) os << (i ? "; " : "") << errors[i];
      *error = os.str();
    }
    return false;
  }
  pending_ = params;
  if (!initialised_) {
    active_ = params;
    return true;
  }
  // Live update: everything except the values that shape the model, which wait for init.
  Params next = params;
  for (const ParamInfo& info : paramTable()) {
    if (info.needs_reinit) info.write(next, info.read(active_));
  }
  active_ = next;
  return true;
}

bool Tracker::prepareFrame(const cv::Mat& image, std::string* error) {
  return convertFrame(image, &frame_, error);
}

double Tracker::confidenceAt(const cv::Mat& image, const AffineState& state,
                             std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return std::numeric_limits<double>::quiet_NaN();
  };
  if (!initialised_) return fail("not tracking: call init first");
  if (!finiteState(state) || !(state.scale > 0.0) || !(state.aspect > 0.0)) {
    return fail("state is not valid: non-finite value, or scale or aspect not positive");
  }
  detail::ConvertedFrame frame;  // local buffers: the tracker is left as it was
  std::string e;
  if (!convertFrame(image, &frame, &e)) return fail(e);
  if (image.size() != frame_size_) {
    std::ostringstream os;
    os << "image size " << image.cols << "x" << image.rows << " differs from the tracked "
       << frame_size_.width << "x" << frame_size_.height;
    return fail(os.str());
  }
  Eigen::MatrixXf patch;
  samplePatches(frame.grey, {state}, active_.template_size, &patch);
  if (mirrored_) mirrorPatch(patch.col(0), active_.template_size);
  L2RlsScores scores;
  model_.evaluate(patch, active_, &scores);
  return scores.confidence(0);
}

double Tracker::confidenceAt(const cv::Mat& image, const cv::Rect2d& box,
                             std::string* error) const {
  if (!finiteBox(box) || !(box.width > 0.0) || !(box.height > 0.0)) {
    if (error) *error = "box has a non-finite value or a side that is not positive";
    return std::numeric_limits<double>::quiet_NaN();
  }
  return confidenceAt(image, boxToState(box, active_.template_size), error);
}

AffineState Tracker::clampToFrame(const AffineState& s) const {
  AffineState c = s;
  c.cx = std::min(std::max(c.cx, 0.0), frame_size_.width - 1.0);
  c.cy = std::min(std::max(c.cy, 0.0), frame_size_.height - 1.0);
  const double t = active_.template_size;
  const double max_side = 2.0 * std::max(frame_size_.width, frame_size_.height);
  c.scale = std::min(std::max(c.scale, 2.0 / t), max_side / t);
  c.aspect = std::min(std::max(c.aspect, 0.05), 20.0);
  c.skew = std::min(std::max(c.skew, -0.7), 0.7);
  return c;
}

void Tracker::fillResult(const AffineState& estimate, TrackResult* result) const {
  result->state = estimate;
  result->corners = stateCorners(estimate, active_.template_size);
  result->box = stateBox(estimate, active_.template_size);
  result->mirrored = mirrored_;
}

TrackResult Tracker::init(const cv::Mat& image, const cv::Rect2d& box) {
  if (!finiteBox(box)) {
    TrackResult r;
    std::ostringstream os;
    os << "init box (" << box.x << ", " << box.y << ", " << box.width << ", " << box.height
       << ") has a non-finite value";
    r.error = os.str();
    return r;
  }
  if (box.width < 2.0 || box.height < 2.0) {
    TrackResult r;
    std::ostringstream os;
    os << "init box " << box.width << "x" << box.height << " is smaller than the minimum 2x2";
    r.error = os.str();
    return r;
  }
  return init(image, boxToState(box, pending_.template_size));
}

TrackResult Tracker::init(const cv::Mat& image, const AffineState& state) {
  TrackResult result;
  StageTimer t0;
  std::string error;
  if (!prepareFrame(image, &error)) {
    result.error = error;
    return result;
  }
  if (!finiteState(state) || state.scale <= 0.0 || state.aspect <= 0.0) {
    std::ostringstream os;
    os << "init state is not valid:";
    struct Field {
      const char* name;
      double value;
      bool positive;  // must also be > 0
    };
    const Field fields[] = {{"cx", state.cx, false},       {"cy", state.cy, false},
                            {"rotation", state.rotation, false}, {"scale", state.scale, true},
                            {"aspect", state.aspect, true}, {"skew", state.skew, false}};
    for (const Field& f : fields) {
      if (!std::isfinite(f.value)) {
        os << " " << f.name << " = " << f.value << " must be finite;";
      } else if (f.positive && f.value <= 0.0) {
        os << " " << f.name << " = " << f.value << " must be > 0 (non-positive);";
      }
    }
    result.error = os.str();
    result.error.pop_back();
    return result;
  }
  const cv::Size size = image.size();
  const double t = pending_.template_size;
  const cv::Rect2d box = stateBox(state, pending_.template_size);
  const cv::Rect2d frame(0, 0, size.width, size.height);
  const double inter = (box & frame).area();
  if (inter < 0.5 * box.area()) {
    std::ostringstream os;
    os << "init box (" << box.x << ", " << box.y << ", " << box.width << ", " << box.height
       << ") lies less than half inside the " << size.width << "x" << size.height << " image";
    result.error = os.str();
    return result;
  }
  if (state.scale * t < 2.0 || state.scale * state.aspect * t < 2.0 ||
      box.width > 4.0 * size.width || box.height > 4.0 * size.height) {
    std::ostringstream os;
    os << "init box size " << box.width << "x" << box.height
       << " is outside 2x2 .. 4x the image size";
    result.error = os.str();
    return result;
  }

  active_ = pending_;
  rng_.seed(static_cast<uint64_t>(active_.seed));
  frame_size_ = size;
  state_ = state;
  mirrored_ = false;

  Eigen::MatrixXf patch;
  samplePatches(frame_.grey, {state_}, active_.template_size, &patch);
  model_.init(patch.col(0), active_.template_size, active_);
  matcher_ = SuperpixelMatcher();
  if (active_.use_superpixel_matching) matcher_.init(frame_.bgr, state_, active_);
  scale_filter_.reset();
  if (active_.use_scale_filter) initShapeFilter(&scale_filter_, state_);
  aspect_filter_.reset();
  if (active_.use_aspect_filter) initShapeFilter(&aspect_filter_, state_);
  translation_filter_.reset();
  if (active_.use_translation_filter) {
    const CentreSize b = centreSize(state_, active_.template_size);
    translation_filter_.init(frame_.bgr, b.centre, b.size, active_);
  }
  saliency_.reset();  // keeps the pyramid masks (about 16 ms to rebuild)
  if (active_.use_global_search) {
    StageTimer ts;
    saliency_.computeFeatures(frame_.colour ? frame_.bgr : frame_.grey8, active_);
    saliency_.learnWeights(state_, active_.template_size, frame_size_, active_);
    ts.setIn(&result, "saliency_update");
    result.saliency_weights_updated = true;
  }
  initialised_ = true;
  last_status_ = TrackStatus::kTracking;
  reported_status_ = TrackStatus::kTracking;
  last_confident_ = state_;
  frames_since_confident_ = 0;

  L2RlsScores scores;
  model_.evaluate(patch, active_, &scores);
  result.ok = true;
  result.status = TrackStatus::kTracking;
  result.confidence = scores.confidence(0);
  fillResult(state_, &result);
  t0.setIn(&result, "total");
  return result;
}

void Tracker::initShapeFilter(ScaleFilter* filter, const AffineState& at) {
  const CentreSize b = centreSize(at, active_.template_size);
  filter->init(frame_.grey8, b.centre, b.size, active_);
}

bool Tracker::detectTranslation(TrackResult* result) {
  const Params& p = active_;
  if (!p.use_translation_filter) {
    translation_filter_.reset();  // switched on again, it starts afresh
    return false;
  }
  StageTimer t;
  const CentreSize b = centreSize(state_, p.template_size);
  // Switched on after an init made without it: trained from the last estimate.
  if (!translation_filter_.initialised()) translation_filter_.init(frame_.bgr, b.centre, b.size, p);
  const bool ok = translation_filter_.detect(frame_.bgr, b.centre, b.size, p);
  t.addTo(result, "translation");
  return ok;
}

double Tracker::translationCost(const AffineState& s) const {
  if (!translation_sure_ || !translation_filter_.hasResponse()) return 0.0;
  const cv::Point2d c(s.cx, s.cy);
  double r = translation_filter_.relativeResponseAt(c);
  // A candidate the filter preferred was searched too: the response over both windows, relative
  // to the higher peak, so that the candidate's particles are read in its own window.
  if (!candidate_response_.empty()) {
    const TranslationResponse& last = translation_filter_.lastResponse();
    const double peak = std::max(last.peak_value, candidate_response_.peak_value);
    r = peak > 0.0 ? std::max(last.at(c), candidate_response_.at(c)) / peak : 0.0;
  }
  return active_.translation_filter_weight * (1.0 - std::min(1.0, std::max(-1.0, r)));
}

void Tracker::stop() {
  initialised_ = false;
  last_status_ = TrackStatus::kNoTarget;
  reported_status_ = TrackStatus::kNoTarget;
}

void Tracker::orientedPatches(const std::vector<AffineState>& states, bool mirrored,
                              Eigen::MatrixXf* patches, cv::Mat* map_buffer) const {
  samplePatches(frame_.grey, states, active_.template_size, patches, map_buffer);
  if (mirrored) mirrorPatches(*patches, active_.template_size);
}

AffineState Tracker::localSearch(const AffineState& centre, bool centre_mirrored,
                                 TrackResult* result, Eigen::VectorXf* best_histogram,
                                 bool* estimate_mirrored, const AffineState* also_around,
                                 double share) {
  const Params& p = active_;
  StageTimer t0;
  // The share `share` of the particles is drawn around `also_around` (see update()):
  //  - case (ii) of §IV moves the search to a saliency candidate whose θ* passed τc; with one
  //    threshold set for every sequence θ* > τc also happens on a wrong region (Girl: a box at
  //    the frame corner), and the paper's local search would then never return. With
  //    local_keep_last_share of the particles around the last estimate, the candidate wins only
  //    if its particles score better;
  //  - after an unconfident frame, recovery_share of them go back to the last confident
  //    estimate.
  // Each particle's transition prior is taken from the centre it was drawn around.
  std::vector<int> origin;
  std::vector<AffineState> particles =
      also_around ? drawParticlesAround(centre, *also_around, share, p, &rng_, &origin)
                  : drawParticles(centre, p, &rng_);
  origin.resize(particles.size(), 0);
  std::vector<const AffineState*> drawn_around(particles.size(), &centre);
  for (size_t i = 0; i < particles.size(); ++i) {
    if (origin[i] == 1) drawn_around[i] = also_around;
  }
  for (AffineState& s : particles) s = clampToFrame(s);
  Eigen::MatrixXf& patches = patches_;
  samplePatches(frame_.grey, particles, p.template_size, &patches, &map_buffer_);
  // Each cloud in its orientation: around `centre` centre_mirrored, around also_around the
  // model's present one (they differ only when a mirrored candidate moved the search).
  for (size_t i = 0; i < particles.size(); ++i) {
    if ((origin[i] == 0 ? centre_mirrored : mirrored_)) {
      mirrorPatch(patches.col(static_cast<Eigen::Index>(i)), p.template_size);
    }
  }
  L2RlsScores scores;
  model_.evaluate(patches, p, &scores);
  // MAP of paper eq. (2): likelihood times transition prior, as a cost to minimise.
  Eigen::VectorXf cost(static_cast<int>(particles.size()));
  for (size_t i = 0; i < particles.size(); ++i) {
    cost(static_cast<int>(i)) = static_cast<float>(
        scores.error(static_cast<int>(i)) / p.likelihood_scale +
        p.motion_prior_weight * transitionCost(particles[i], *drawn_around[i], p));
  }
  // The translation filter's verdict (use_translation_filter): a particle whose centre the
  // filter of target against surroundings does not answer pays for it.
  if (translation_sure_) {
    for (size_t i = 0; i < particles.size(); ++i) {
      cost(static_cast<int>(i)) += static_cast<float>(translationCost(particles[i]));
    }
  }
  // The jump penalty (params.hpp, jump_penalty): with a second cloud, the particles drawn
  // around `centre` pay for their distance from the last estimate beyond the free distance. In
  // case (ii) `centre` is the candidate; after an unconfident frame without one it is the last
  // estimate itself, and the penalty then adds to the transition prior of the particles that
  // strayed farther than the free distance. The refine guard below compares the combination's
  // own MAP cost, which has no penalty term, with the best particle's, which has it: a
  // combination from the penalised cloud passes the guard a little more easily (the measured
  // behaviour; params.hpp).
  if (also_around && p.jump_penalty > 0.0) {
    const double width = state_.scale * p.template_size;
    for (size_t i = 0; i < particles.size(); ++i) {
      if (origin[i] == 1) continue;
      const double d = std::hypot(particles[i].cx - state_.cx, particles[i].cy - state_.cy) / width;
      const double capped = p.jump_max_distance > 0.0 ? std::min(d, p.jump_max_distance) : d;
      cost(static_cast<int>(i)) +=
          static_cast<float>(p.jump_penalty * std::max(0.0, capped - p.jump_free_distance));
    }
  }
  t0.addTo(result, "l2rls");

  // Rank by L2-RLS; with superpixel matching, re-rank the Ns best by the joint likelihood.
  std::vector<int> order;
  Eigen::VectorXf likelihood;
  if (p.use_superpixel_matching && matcher_.initialised()) {
    t0.restart();
    order = smallestIndices(cost, p.num_superpixel_candidates);
    std::vector<AffineState> chosen;
    Eigen::VectorXf e1(static_cast<int>(order.size()));
    // The transition prior of the chosen, needed only when it multiplies the joint likelihood.
    Eigen::VectorXf prior = Eigen::VectorXf::Zero(static_cast<int>(order.size()));
    for (size_t i = 0; i < order.size(); ++i) {
      const AffineState& s = particles[static_cast<size_t>(order[i])];
      chosen.push_back(s);
      if (p.joint_motion_prior) {
        prior(static_cast<int>(i)) = static_cast<float>(
            p.motion_prior_weight * transitionCost(s, *drawn_around[order[i]], p));
      }
      // e_v1: the L2-RLS error alone when the prior multiplies the joint likelihood below.
      e1(static_cast<int>(i)) = cost(order[i]) - prior(static_cast<int>(i));
    }
    Eigen::MatrixXf histograms;
    Eigen::VectorXf e2;
    matcher_.score(frame_.bgr, chosen, p, &histograms, &e2);
    Eigen::VectorXf joint = jointLikelihood(e1, e2, p.appearance_weight);
    if (p.joint_motion_prior) {
      // MAP of eq. (2) with the joint likelihood of eq. (condce): p(y|x)·p(x|x_{t−1}). Inside
      // e_v1 the prior would be range-normalised with it and lose its scale; the colour cue,
      // which ranks near-by candidates only weakly, then pulls the estimate away step by step.
      joint = (joint.array() * (-prior.array()).exp()).matrix();
    }
    // Sort the chosen by decreasing joint likelihood.
    const std::vector<int> by_joint = smallestIndices(-joint, static_cast<int>(order.size()));
    std::vector<int> reordered;
    likelihood.resize(static_cast<int>(order.size()));
    for (size_t i = 0; i < by_joint.size(); ++i) {
      reordered.push_back(order[static_cast<size_t>(by_joint[i])]);
      likelihood(static_cast<int>(i)) = joint(by_joint[i]);
    }
    *best_histogram = histograms.col(by_joint[0]);
    order = reordered;
    t0.addTo(result, "superpixel");
  } else {
    const int keep = std::max(p.num_refine, 1);
    order = smallestIndices(cost, keep);
    likelihood.resize(static_cast<int>(order.size()));
    for (size_t i = 0; i < order.size(); ++i) {
      likelihood(static_cast<int>(i)) = std::exp(cost(order[0]) - cost(order[i]));
    }
  }

  AffineState estimate = particles[static_cast<size_t>(order[0])];
  // The refinement below combines particles of the best one's cloud only: one orientation.
  *estimate_mirrored = origin[static_cast<size_t>(order[0])] == 0 ? centre_mirrored : mirrored_;
  if (p.use_refinement && model_.basis().cols() > 0 && p.num_refine > 1 && order.size() > 1) {
    t0.restart();
    // The Nl best drawn around the same centre as the best: a combination of states from the
    // two clouds of drawParticlesAround would land between them, on neither.
    std::vector<int> pick;  // positions in `order`
    for (size_t i = 0; i < order.size() && static_cast<int>(pick.size()) < p.num_refine; ++i) {
      if (drawn_around[order[i]] == drawn_around[order[0]]) pick.push_back(static_cast<int>(i));
    }
    const int nl = static_cast<int>(pick.size());
    Eigen::MatrixXf cand(patches.rows(), nl);
    std::vector<AffineState> states;
    Eigen::VectorXd alpha0(nl);
    for (int i = 0; i < nl; ++i) {
      const int o = order[static_cast<size_t>(pick[static_cast<size_t>(i)])];
      cand.col(i) = patches.col(o);
      states.push_back(particles[static_cast<size_t>(o)]);
      alpha0(i) = std::max(1e-12, static_cast<double>(likelihood(pick[static_cast<size_t>(i)])));
    }
    // Rows (pixels) kept in eq. (refin): all (rows empty), or with refine_mask_occlusion those
    // that no candidate's square templates mark occluded (|e| ≥ τ_occ); all again if fewer than
    // a quarter would remain (the fit would rest on too few pixels).
    std::vector<int> rows;
    if (p.refine_mask_occlusion) {
      L2RlsScores cs;
      Eigen::MatrixXf occ;
      model_.evaluate(cand, p, &cs, &occ);
      rows = unoccludedRows(occ, p.occlusion_threshold, static_cast<int>(cand.rows()) / 4);
    }
    const int d = rows.empty() ? static_cast<int>(cand.rows()) : static_cast<int>(rows.size());
    Eigen::MatrixXd m(d, nl);
    Eigen::MatrixXd dict(d, model_.basis().cols());
    for (int r = 0; r < d; ++r) {
      const int src = rows.empty() ? r : rows[static_cast<size_t>(r)];
      for (int i = 0; i < nl; ++i) m(r, i) = cand(src, i) - model_.mean()(src);
      dict.row(r) = model_.basis().row(src).cast<double>();
    }
    const RefinementResult refined = refineCombination(m, dict, alpha0, p);
    if (refined.alpha.allFinite() && refined.alpha.sum() > 0.5) {
      const AffineState combined = clampToFrame(combineStates(states, refined.alpha));
      bool accept = true;
      if (p.refine_guard) {
        // The combined state's own patch, scored by the same MAP cost as the particles.
        Eigen::MatrixXf patch;
        orientedPatches({combined}, *estimate_mirrored, &patch);
        L2RlsScores s;
        model_.evaluate(patch, p, &s);
        double c = s.error(0) / p.likelihood_scale +
                   p.motion_prior_weight * transitionCost(combined, *drawn_around[order[0]], p);
        c += translationCost(combined);
        accept = c <= cost(order[0]);
      }
      if (accept) estimate = combined;
    }
    t0.addTo(result, "refinement");
  }
  return estimate;
}

TrackResult Tracker::update(const cv::Mat& image) {
  TrackResult result;
  StageTimer t_start;
  if (!initialised_) {
    result.error = "not tracking: call init first";
    result.status = TrackStatus::kNoTarget;
    return result;
  }
  std::string error;
  if (!prepareFrame(image, &error)) {
    result.error = error;
    result.status = reported_status_;
    fillResult(state_, &result);
    return result;
  }
  if (image.size() != frame_size_) {
    std::ostringstream os;
    os << "image size changed from " << frame_size_.width << "x" << frame_size_.height << " to "
       << image.cols << "x" << image.rows << "; tracking stopped, re-initialise";
    result.error = os.str();
    stop();
    result.status = TrackStatus::kNoTarget;
    return result;
  }
  const Params& p = active_;
  result.timings_ms["l2rls"] = 0.0;
  result.cpu_timings_ms["l2rls"] = 0.0;

  // ---- global search and integration mechanism (paper §III-IV), src/core/global_search.cpp ----
  AffineState centre = state_;
  bool skip_local = false;
  double theta_star = 0.0;
  AffineState best_candidate = state_;
  bool candidate_mirrored = mirrored_;
  if (p.use_global_search) {
    globalSearch(&result, &centre, &best_candidate, &theta_star, &skip_local, &candidate_mirrored);
  }

  // ---- translation filter (not in the paper, params.hpp use_translation_filter) ----
  // A saliency candidate that would move the search (cases (i) and (ii)) must also answer the
  // filter better than the window around the last estimate does; otherwise case (iii).
  double candidate_peak = 0.0;
  candidate_response_ = TranslationResponse();
  const bool moved = result.search_case == SearchCase::kAcceptCandidate ||
                     result.search_case == SearchCase::kLocalAtCandidate;
  if (moved && p.use_translation_filter && p.translation_filter_check_candidates &&
      translation_filter_.initialised()) {
    StageTimer tc;
    const CentreSize c = centreSize(best_candidate, p.template_size);
    if (translation_filter_.detect(frame_.bgr, c.centre, c.size, p)) {
      candidate_peak = translation_filter_.peakValue();
      candidate_response_ = translation_filter_.lastResponse();
    }
    tc.addTo(&result, "translation");
  }
  const bool have_translation = detectTranslation(&result);
  // The filter steers the search only while its own peak stands out (translation_filter_min_psr):
  // after the target has left or changed, its peak is wherever the window resembles the model.
  translation_sure_ = have_translation && translation_filter_.psr() >= p.translation_filter_min_psr;
  if (moved && translation_sure_ && p.translation_filter_check_candidates &&
      candidate_peak < translation_filter_.peakValue()) {
    candidate_response_ = TranslationResponse();  // vetoed: its window is not searched
    result.search_case = SearchCase::kLocalAtLast;
    centre = state_;
    skip_local = false;
    candidate_mirrored = mirrored_;
  }
  AffineState at_peak = state_;  // the last estimate moved to the filter's peak
  if (translation_sure_ && p.translation_filter_centre) {
    at_peak.cx = translation_filter_.peak().x;
    at_peak.cy = translation_filter_.peak().y;
    at_peak = clampToFrame(at_peak);
    if (result.search_case != SearchCase::kLocalAtCandidate) centre = at_peak;
  }

  // use_superpixel_matching is a live parameter: switched on after an init made without it, the
  // HSV template H_t starts from the last estimate (as init starts it from the init box).
  if (p.use_superpixel_matching && !matcher_.initialised()) matcher_.init(frame_.bgr, state_, p);

  // ---- local search (paper §V) ----
  // Particles stay around the last estimate (local_keep_last_share) only while that estimate was
  // confident: after a low-confidence or lost frame it is most likely not on the target (it left
  // the frame or was hidden), and holding particles there delays re-acquisition at the candidate
  // (test_occlusion: target leaving a crop window, IoU after its return 0.27 without this gate).
  const bool at_candidate = result.search_case == SearchCase::kLocalAtCandidate;
  const AffineState* other = nullptr;
  double share = 0.0;
  if (at_candidate && last_status_ == TrackStatus::kTracking) {
    other = &at_peak;
    share = p.local_keep_last_share;
  } else if (last_status_ != TrackStatus::kTracking && p.recovery_share > 0.0 &&
             frames_since_confident_ <= p.recovery_frames) {
    // After an unconfident frame, recovery_share of the particles goes back to the last
    // confident estimate (params.hpp, recovery_share).
    other = &last_confident_;
    share = p.recovery_share;
    result.recovery_search = !skip_local;
  }
  Eigen::VectorXf best_histogram;
  // Case 1 (or a dual search) takes the candidate's orientation; a local search the one of
  // the particle it ends on. Only case 2 centres a cloud on a (possibly mirrored) candidate.
  bool estimate_mirrored = skip_local ? candidate_mirrored : mirrored_;
  AffineState estimate =
      skip_local ? best_candidate
                 : localSearch(centre, at_candidate ? candidate_mirrored : mirrored_, &result,
                               &best_histogram, &estimate_mirrored, other, share);
  estimate = clampToFrame(estimate);

  // ---- scale filter (not in the paper, params.hpp use_scale_filter): the scale of the estimate
  // from a correlation filter over scales instead of the L2-RLS likelihood ----
  if (p.use_scale_filter) {
    StageTimer ts;
    // Switched on after an init made without it: trained from the last estimate, as the HSV
    // template above.
    if (!scale_filter_.initialised()) initShapeFilter(&scale_filter_, state_);
    const CentreSize b = centreSize(estimate, p.template_size);
    const double factor = scale_filter_.detect(frame_.grey8, b.centre, b.size, p);
    estimate.scale *= factor;
    estimate = clampToFrame(estimate);
    ts.addTo(&result, "scale");
  } else {
    scale_filter_.reset();  // switched off: switched on again, it starts afresh
  }
  // ---- aspect filter (not in the paper, params.hpp use_aspect_filter): the same filter over the
  // height/width ratio at a constant area, after the scale ----
  if (p.use_aspect_filter) {
    StageTimer ts;
    if (!aspect_filter_.initialised()) initShapeFilter(&aspect_filter_, state_);
    const CentreSize b = centreSize(estimate, p.template_size);
    const double factor = aspect_filter_.detect(frame_.grey8, b.centre, b.size, p);
    estimate.aspect *= factor;         // height × √factor, width / √factor: the area is kept
    estimate.scale /= std::sqrt(factor);
    estimate = clampToFrame(estimate);
    ts.addTo(&result, "scale");
  } else {
    aspect_filter_.reset();
  }

  // ---- confidence of the estimate and status ----
  StageTimer t0;
  mirrored_ = estimate_mirrored;  // reported by fillResult
  Eigen::MatrixXf patch;
  orientedPatches({estimate}, mirrored_, &patch);
  L2RlsScores scores;
  model_.evaluate(patch, p, &scores);
  result.confidence = scores.confidence(0);
  result.occlusion_ratio = scores.occlusion_ratio(0);
  if (have_translation) {
    result.translation_psr = translation_filter_.psr();
    result.translation_response =
        translation_filter_.relativeResponseAt(cv::Point2d(estimate.cx, estimate.cy));
  }
  // The model's status (the L2-RLS confidence alone) steers the next frame's search. With the
  // translation filter the reported one is the filter's peak-to-sidelobe ratio against
  // status_low_psr / status_lost_psr (calibrated on dev + val, docs/ACCURACY.md), lost below
  // lost_threshold as well; the status thresholds never change the boxes.
  TrackStatus model_status = TrackStatus::kTracking;
  if (result.confidence < p.lost_threshold) {
    model_status = TrackStatus::kLost;
  } else if (result.confidence < p.low_confidence_threshold) {
    model_status = TrackStatus::kLowConfidence;
  }
  result.status = model_status;
  if (have_translation) {
    if (result.confidence < p.lost_threshold || result.translation_psr < p.status_lost_psr) {
      result.status = TrackStatus::kLost;
    } else if (result.translation_psr < p.status_low_psr) {
      result.status = TrackStatus::kLowConfidence;
    } else {
      result.status = TrackStatus::kTracking;
    }
  }

  // ---- model updates (paper Algorithm 2, lines 22-25); none below update_min_confidence, so
  // the models do not learn the background or an occluder ----
  const bool learn = result.confidence >= p.update_min_confidence;
  if (learn) {
    model_.addTrackedPatch(patch.col(0), p);
  }
  t0.addTo(&result, "l2rls");
  // Off, a filter was reset above and is not initialised.
  if (learn && (scale_filter_.initialised() || aspect_filter_.initialised())) {
    t0.restart();
    const CentreSize b = centreSize(estimate, p.template_size);
    if (scale_filter_.initialised()) scale_filter_.update(frame_.grey8, b.centre, b.size, p);
    if (aspect_filter_.initialised()) aspect_filter_.update(frame_.grey8, b.centre, b.size, p);
    t0.addTo(&result, "scale");
  }
  if (have_translation && learn && result.translation_psr >= p.translation_filter_update_psr) {
    t0.restart();
    const CentreSize b = centreSize(estimate, p.template_size);
    translation_filter_.update(frame_.bgr, b.centre, b.size, p);
    t0.addTo(&result, "translation");
  }
  if (p.use_superpixel_matching && matcher_.initialised() && learn) {
    t0.restart();
    if (best_histogram.size() != kHistogramLength) {
      Eigen::MatrixXf h;
      Eigen::VectorXf e;
      matcher_.score(frame_.bgr, {estimate}, p, &h, &e);
      best_histogram = h.col(0);
    }
    matcher_.updateTemplate(best_histogram, p);
    t0.addTo(&result, "superpixel");
  }
  if (p.use_global_search && theta_star > p.tau_weight) {
    t0.restart();
    saliency_.learnWeights(estimate, p.template_size, frame_size_, p);
    result.saliency_weights_updated = true;
    t0.setIn(&result, "saliency_update");
  }

  state_ = estimate;
  last_status_ = model_status;
  reported_status_ = result.status;
  if (model_status == TrackStatus::kTracking) {
    last_confident_ = estimate;
    frames_since_confident_ = 0;
  } else if (frames_since_confident_ < std::numeric_limits<int>::max()) {
    ++frames_since_confident_;
  }
  result.ok = true;
  fillResult(state_, &result);
  t_start.setIn(&result, "total");
  return result;
}

}  // namespace sht
