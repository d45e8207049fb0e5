// The models' life cycle in one place: which models a parameter switches on and off, how each
// is trained, reset and brought in line with the parameters, and the updates of Tracker::learn
// (paper Algorithm 2, lines 22-25, with this package's filters). A new model or cue is added to
// switchable() and, if it learns from the estimate, to updateModels().
#include <array>

#include "sht_tracker/warp.hpp"
#include "stage_timer.hpp"
#include "tracker_impl.hpp"

namespace sht {
using detail::CentreSize;
using detail::StageTimer;
using detail::addTimings;
using detail::centreSize;

// The switchable models, in the order init has always trained them.
std::array<detail::SwitchableModel, 4> Tracker::Impl::switchable() {
  const Params& p = active_;
  auto shape = [this](ScaleFilter* filter) {
    return [this, filter](const AffineState& at) { initShapeFilter(filter, at); };
  };
  return {{
      {p.use_superpixel_matching, matcher_.initialised(),
       [this](const AffineState& at) { matcher_.init(frame_->bgr, at, active_); },
       [this] { matcher_ = SuperpixelMatcher(); }, "superpixel"},
      {p.use_scale_filter, scale_filter_.initialised(), shape(&scale_filter_),
       [this] { scale_filter_.reset(); }, "scale"},
      {p.use_aspect_filter, aspect_filter_.initialised(), shape(&aspect_filter_),
       [this] { aspect_filter_.reset(); }, "scale"},
      {p.use_translation_filter, translation_filter_.initialised(),
       [this](const AffineState& at) {
         const CentreSize b = centreSize(at, active_.template_size);
         translation_filter_.init(frame_->bgr, b.centre, b.size, active_);
       },
       [this] { translation_filter_.reset(); }, "translation"},
  }};
}

void Tracker::Impl::trainModels(const AffineState& at) {
  for (detail::SwitchableModel& m : switchable()) {
    m.reset();
    if (m.on) m.train(at);
  }
}

// A model switched on after an init made without it is trained from the last estimate on this
// frame, as init trains it from the init box; one switched off is reset.
bool Tracker::Impl::syncModels(TrackResult* result) {
  const bool translation_before = translation_filter_.initialised();
  for (detail::SwitchableModel& m : switchable()) {
    if (!m.on) {
      m.reset();
    } else if (!m.initialised) {
      StageTimer t;
      m.train(state_);
      t.addTo(result, m.stage);
    }
  }
  return !translation_before && translation_filter_.initialised();
}

void Tracker::Impl::initShapeFilter(ScaleFilter* filter, const AffineState& at) {
  const CentreSize b = centreSize(at, active_.template_size);
  filter->init(frame_->grey8, b.centre, b.size, active_);
}

// The models are independent of one another: with threads, the L2-RLS templates, the shape
// filters and the HSV template learn beside the translation filter and the saliency weights.
void Tracker::Impl::updateModels(detail::PendingLearning* what, TrackResult* timings) {
  const Params& p = active_;
  const AffineState& estimate = what->estimate;
  const detail::Assessment& assessment = what->assessment;
  Eigen::VectorXf& histogram = what->histogram;
  const bool learn = assessment.learn;
  const CentreSize b = centreSize(estimate, p.template_size);
  TrackResult first, second;  // each group's timings, on its own thread; merged below
  auto appearance = [&] {
    StageTimer t0;
    if (learn) model_.addTrackedPatch(assessment.patch.col(0), p);
    t0.addTo(&first, "l2rls");
    // Off, a filter was reset by syncModels and is not initialised. With
    // scale_filter_update_psr they learn only while the translation filter's peak stands out.
    const bool shape_sure =
        !(what->have_translation && what->translation_psr < p.scale_filter_update_psr);
    if (learn && shape_sure && (scale_filter_.initialised() || aspect_filter_.initialised())) {
      t0.restart();
      for (ScaleFilter* f : {&scale_filter_, &aspect_filter_}) {
        if (f->initialised()) f->update(frame_->grey8, b.centre, b.size, p, pool());
      }
      t0.addTo(&first, "scale");
    }
    if (p.use_superpixel_matching && matcher_.initialised() && learn) {
      t0.restart();
      if (histogram.size() != kHistogramLength) {  // the local search did not rank by colour
        Eigen::MatrixXf h;
        Eigen::VectorXf e;
        matcher_.score(frame_->bgr, {estimate}, p, &h, &e, pool());
        histogram = h.col(0);
      }
      matcher_.updateTemplate(histogram, p);
      t0.addTo(&first, "superpixel");
    }
  };
  auto surroundings = [&] {
    StageTimer t0;
    if (what->have_translation && learn &&
        what->translation_psr >= p.translation_filter_update_psr) {
      translation_filter_.update(frame_->bgr, b.centre, b.size, p);
      t0.addTo(&second, "translation");
    }
    if (p.use_global_search && what->theta_star > p.tau_weight) {
      t0.restart();
      saliency_.learnWeights(estimate, p.template_size, frame_size_, p);
      t0.setIn(&second, "saliency_update");
    }
  };
  pool()->runBoth(appearance, surroundings);
  addTimings(first, timings);
  addTimings(second, timings);
}

}  // namespace sht
