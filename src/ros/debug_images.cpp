#include "debug_images.hpp"

#include "sht_tracker/TrackedObject.h"
#include "sht_tracker/tracker.hpp"

namespace sht_tracker {

DebugPlan planDebugImages(const DebugWanted& wanted, const BufferedFrame& frame,
                          const FrameOutcome& outcome, int debug_target, const sht::Tracker* t,
                          const std::vector<float>& histogram) {
  DebugPlan plan;
  plan.frame = frame;
  plan.image = outcome.image;
  plan.candidates_of = debug_target;
  plan.overlay = wanted.overlay && !outcome.image.empty();
  if (plan.overlay) {
    for (const TargetAnswer& a : outcome.answers) {
      OverlayTarget o;
      o.id = a.id;
      o.result = a.result;
      o.has_estimate = a.result.status != sht::TrackStatus::kNoTarget;
      plan.targets.push_back(std::move(o));
    }
  }
  if (!wanted.saliency && !wanted.superpixels) return plan;
  const TargetAnswer* chosen = nullptr;
  for (size_t i = 0; i < outcome.answers.size(); ++i) {
    if (outcome.answers[i].id != debug_target) continue;
    chosen = &outcome.answers[i];
    plan.debug_index = int(i);
  }
  if (chosen == nullptr || t == nullptr) {
    plan.target_missing = true;
    plan.debug_index = -1;
    return plan;
  }
  if (!chosen->updated) return plan;  // the maps belong to an earlier frame
  plan.result = chosen->result;
  plan.params = t->params();
  if (wanted.saliency && !t->saliencyMap().empty()) {
    plan.saliency = true;
    plan.saliency_map = t->saliencyMap().clone();
    plan.binary_map = t->binarySaliencyMap().clone();
  }
  if (wanted.superpixels) {
    plan.histogram =
        Eigen::Map<const Eigen::VectorXf>(histogram.data(), Eigen::Index(histogram.size()));
    plan.superpixels =
        canDrawSuperpixels(outcome.image.size(), plan.result, plan.histogram, plan.params);
  }
  return plan;
}

uint8_t debugBits(const DebugPlan& plan, int index) {
  uint8_t bits = plan.overlay ? TrackedObject::DEBUG_OVERLAY : 0;
  if (index == plan.debug_index && plan.saliency) bits |= TrackedObject::DEBUG_SALIENCY;
  if (index == plan.debug_index && plan.superpixels) bits |= TrackedObject::DEBUG_SUPERPIXELS;
  return bits;
}

DebugImages drawDebugImages(const DebugPlan& plan) {
  DebugImages images;
  if (plan.overlay) images.overlay = drawTargetsOverlay(plan.image, plan.targets, plan.candidates_of);
  if (plan.saliency) {
    images.saliency = drawSaliency(plan.saliency_map, plan.binary_map, plan.image.size(),
                                   plan.result, plan.params.template_size, plan.params.tau_low,
                                   plan.params.tau_high);
  }
  if (plan.superpixels) {
    images.superpixels = drawSuperpixels(plan.image, plan.result, plan.histogram, plan.params);
  }
  return images;
}

}  // namespace sht_tracker
