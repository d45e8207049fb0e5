// sht::Tracker's hidden implementation: the stages, their state, and the steps of one frame
// (paper Fig. 1). tracker.cpp: frames, init, the update pipeline, the shape filters, the status
// and the model updates; global_search.cpp: the global search and the integration mechanism;
// local_search.cpp: the local search. Private to the core library.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sht_tracker/l2rls.hpp"
#include "sht_tracker/params.hpp"
#include "sht_tracker/particle_filter.hpp"
#include "sht_tracker/saliency.hpp"
#include "sht_tracker/scale_filter.hpp"
#include "sht_tracker/superpixel_matching.hpp"
#include "sht_tracker/tracker.hpp"
#include "sht_tracker/translation_filter.hpp"
#include "sht_tracker/types.hpp"
#include "work_pool.hpp"

namespace sht {
namespace detail {

// The pool that splits one frame's work (Params::threads).
class PoolHandle {
 public:
  PoolHandle() : pool_(std::make_unique<WorkPool>(1)) {}
  void resize(int threads) {
    if (pool_->size() != threads) pool_->resize(threads);
  }
  WorkPool* get() const { return pool_.get(); }

 private:
  std::unique_ptr<WorkPool> pool_;
};

// The translation filter's responses that score the particles (translationCost): its response
// around the last estimate and at a candidate it preferred, while it is sure (min_psr).
struct FilterVerdict {
  bool sure = false;
  TranslationResponse last;
  TranslationResponse candidate;
};

// An accepted frame as the stages use it (convertFrame). grey8 and bgr may be views of the
// caller's image (no copy); the flags say so, so that the next frame's conversion does not
// write into the caller's buffer.
struct ConvertedFrame {
  cv::Mat grey;   // CV_32FC1 in [0, 1]
  cv::Mat grey8;  // CV_8UC1
  cv::Mat bgr;    // CV_8UC3
  bool colour = false;
  bool grey8_is_view = false;
  bool bgr_is_view = false;
};

// The scale and translation filters work on a state's axis-aligned box: its centre and size.
struct CentreSize {
  cv::Point2d centre;
  cv::Size2d size;
};
CentreSize centreSize(const AffineState& s, int template_size);

// Adds one part's stage timings to the frame's result.
void addTimings(const TrackResult& from, TrackResult* to);

// Checks an input frame and converts it into *out; false with *error naming the problem.
bool convertFrame(const cv::Mat& image, ConvertedFrame* out, std::string* error);

// A model that a parameter switches on and off while tracking (Impl::switchable).
struct SwitchableModel {
  bool on;           // its parameter
  bool initialised;  // trained
  std::function<void(const AffineState&)> train;  // from scratch, at a state, on this frame
  std::function<void()> reset;                    // forgotten: switched on again, starts afresh
  const char* stage;                              // the stage its training time counts in
};

// What a MultiTracker computes once per frame for all its targets: the converted frame (or
// why it could not be converted) and the saliency maps, when a target searches globally
// (used by the targets whose saliency_size is maps->side()).
struct SharedFrame {
  ConvertedFrame frame;
  bool ok = false;
  std::string error;
  const SaliencySearch* maps = nullptr;
};

// What the global search, the integration mechanism (paper §III-IV) and the translation
// filter's check decide for the local search. One value per decision, passed from step to step:
// no step reads another's decision out of the result or out of a member.
struct SearchPlan {
  SearchCase search_case = SearchCase::kLocalOnly;  // the integration's case; reported as is
  AffineState centre;               // where the local search is centred
  AffineState best_candidate;       // the best candidate; after a dual search, its winner
  bool candidate_mirrored = false;  // best_candidate's orientation
  double theta_star = 0.0;          // θ*: the best candidate's L2-RLS confidence
  bool skip_local = false;          // case (i), or a dual search that has decided
  // The filter's verdict that scores the particles. Until checkTranslation it is the previous
  // frame's: the dual search runs beside this frame's filter detection.
  FilterVerdict verdict;
  AffineState at_peak;              // the last estimate moved to the filter's peak (when sure)
};

// The best of the saliency candidates (and the samples around them).
struct CandidateScore {
  AffineState state;
  double theta_star = 0.0;
  bool mirrored = false;
};

// The saliency candidates after the coarse pass: those to sample around, best first, and those
// that keep their centroid's score.
struct CoarseCandidates {
  std::vector<AffineState> to_sample;
  std::vector<CandidateScore> settled;
};

// The translation filter around the last estimate this frame.
struct FilterAnswer {
  bool have_response = false;    // it answered
  bool was_initialised = false;  // it was trained before this frame (not switched on just now)
};

// One local search's particles; each one's transition prior is taken from the centre it was
// drawn around (origin 0: the search's centre, 1: the second cloud's).
struct ParticleCloud {
  std::vector<AffineState> particles;
  std::vector<int> origin;
  std::vector<const AffineState*> drawn_around;
};

// The particles the local search keeps, best first, with the likelihood of each and the HSV
// histogram of the best (empty when the superpixels did not rank them).
struct Ranking {
  std::vector<int> order;
  Eigen::VectorXf likelihood;
  Eigen::VectorXf best_histogram;
};

// One state's cost in a local search, a sum to minimise: paper eq. (2)'s MAP (the L2-RLS error
// over likelihood_scale plus the weighted transition prior) and this package's two terms. The
// particles' ranking and the refinement's guard both take it from Impl::stateCost.
struct StateCost {
  double map = 0.0;     // eq. (2)
  double filter = 0.0;  // the translation filter's verdict (translationCost); 0 unless sure
  double jump = 0.0;    // the jump penalty; 0 outside the penalised cloud
  // The particles' ranking sums the terms in float, the guard (refine) in double.
  float ranked() const {
    float c = static_cast<float>(map);
    c += static_cast<float>(filter);
    c += static_cast<float>(jump);
    return c;
  }
  double total() const { return map + filter + jump; }
};

// A local search's estimate, its orientation and its HSV histogram (may be empty).
struct LocalEstimate {
  AffineState state;
  bool mirrored = false;
  Eigen::VectorXf histogram;
};

// The dual local search's winner (integrate, dual_local_search).
struct DualOutcome {
  LocalEstimate winner;
  bool candidate_won = false;
};

// The estimate as the appearance model sees it.
struct Assessment {
  Eigen::MatrixXf patch;                            // in the model's orientation
  TrackStatus model_status = TrackStatus::kNoTarget;  // the L2-RLS confidence's alone
  bool learn = false;                               // confidence ≥ update_min_confidence
};

// What an answered frame leaves for its model updates (Tracker::learn): they read the frame
// (frame_, and the saliency maps it borrowed) and these.
struct PendingLearning {
  bool due = false;  // an answer's updates have not run yet
  AffineState estimate;
  Assessment assessment;
  Eigen::VectorXf histogram;  // the estimate's HSV histogram, when the local search had it
  double theta_star = 0.0;
  bool have_translation = false;  // the translation filter answered this frame
  double translation_psr = 0.0;
};

}  // namespace detail

class Tracker::Impl {
 public:
  explicit Impl(const Params& params);

  bool setParams(const Params& params, std::string* error);
  TrackResult init(const cv::Mat& image, const AffineState& state);
  // `shared` (MultiTracker): the frame already converted, and maybe its saliency maps.
  TrackResult update(const cv::Mat& image, const detail::SharedFrame* shared = nullptr);
  // update() in two halves: the estimate and status (the state moves to them), then the model
  // updates. answer() runs the last answer's pending updates first.
  TrackResult answer(const cv::Mat& image, const detail::SharedFrame* shared = nullptr);
  void learn(TrackResult* timings);
  bool learningPending() const { return learning_.due; }
  void stop();
  double confidenceAt(const cv::Mat& image, const AffineState& state, std::string* error) const;

  Params active_;
  Params pending_;
  bool initialised_ = false;
  AffineState state_;
  cv::Size frame_size_;
  SaliencySearch saliency_;
  SuperpixelMatcher matcher_;

 private:
  // ---- the steps of answer(), in order (docs/ARCHITECTURE.md walks them) ----
  // Checks and converts the frame; false with result->error (and the state to report) set.
  bool acceptFrame(const cv::Mat& image, const detail::SharedFrame* shared, TrackResult* result);
  // The models' life cycle (models.cpp): every switchable model trained at `at` when on
  // (init), or brought in line with the parameters (each frame; true when the translation
  // filter was trained only now: it then answers for no candidate this frame).
  void trainModels(const AffineState& at);
  bool syncModels(TrackResult* result);
  std::array<detail::SwitchableModel, 4> switchable();
  // The plan before the searches: centred on the last estimate, last frame's verdict.
  detail::SearchPlan startPlan() const;
  // Global search and integration (paper §III-IV, global_search.cpp).
  void globalSearch(detail::SearchPlan* plan, TrackResult* result);
  // The global search and the translation filter around the last estimate, side by side on
  // two threads when there are.
  detail::FilterAnswer searchGlobally(detail::SearchPlan* plan, bool translation_new,
                                      TrackResult* result);
  // The filter's veto of a candidate that would move the search but answers it worse than the
  // last estimate's window, and this frame's verdict that scores the local search's particles.
  void checkTranslation(const detail::FilterAnswer& answer, detail::SearchPlan* plan,
                        TrackResult* result);
  // The local search the plan calls for, with its second cloud (local_search.cpp).
  detail::LocalEstimate searchLocally(const detail::SearchPlan& plan, TrackResult* result);
  // The scale and aspect filters (not in the paper) on the estimate.
  AffineState fitShape(AffineState estimate, TrackResult* result);
  // The estimate's confidence and the reported status.
  detail::Assessment assess(const AffineState& estimate, bool have_translation,
                            TrackResult* result) const;
  // Model updates (paper Algorithm 2, lines 22-25); their stage timings into *timings.
  void updateModels(detail::PendingLearning* what, TrackResult* timings);
  // Back to the tracker's own frame and maps after a MultiTracker's frame.
  void unshare();
  // The estimate becomes the state; the status history for the next frame's search.
  void commit(const AffineState& estimate, TrackStatus model_status,
              const detail::SearchPlan& plan, TrackResult* result);

  // ---- global search (global_search.cpp) ----
  std::vector<AffineState> findCandidates(TrackResult* result);
  detail::CandidateScore scoreCandidates(const std::vector<AffineState>& candidates);
  detail::CoarseCandidates rankCentroids(const std::vector<AffineState>& candidates);
  void integrate(const detail::CandidateScore& best, detail::SearchPlan* plan,
                 TrackResult* result);
  detail::DualOutcome dualSearch(const detail::SearchPlan& plan, TrackResult* result);

  // ---- local search (paper §V, local_search.cpp) ----
  // Around `centre`, in orientation `centre_mirrored`, the particles scored with `verdict`;
  // with `also_around`, the share `share` of them is drawn around that state instead, in the
  // model's orientation.
  detail::LocalEstimate localSearch(const AffineState& centre, bool centre_mirrored,
                                    const detail::FilterVerdict& verdict, TrackResult* result,
                                    const AffineState* also_around = nullptr, double share = 0.0);
  detail::ParticleCloud drawCloud(const AffineState& centre, const AffineState* also_around,
                                  double share);
  // The particles' patches into patches_, each cloud in its orientation.
  void sampleCloud(const detail::ParticleCloud& cloud, bool centre_mirrored);
  // The cost of each particle (stateCost), ranked in float.
  Eigen::VectorXf particleCosts(const detail::ParticleCloud& cloud, bool two_clouds,
                                const detail::FilterVerdict& verdict) const;
  // One state's cost: `error` its L2-RLS error, `drawn_around` the centre its transition prior
  // is taken from; `penalised`: it pays the jump penalty (a particle of the cloud drawn around
  // the search's centre when there is a second cloud).
  detail::StateCost stateCost(const AffineState& s, double error, const AffineState& drawn_around,
                              const detail::FilterVerdict& verdict, bool penalised) const;
  // Best first: by the joint likelihood with the superpixels, or by the cost.
  detail::Ranking rankParticles(const detail::ParticleCloud& cloud, const Eigen::VectorXf& cost,
                                TrackResult* result);
  // The linear combination of the best particles (paper §V-C), if its own cost is no worse.
  AffineState refine(const detail::ParticleCloud& cloud, const Eigen::VectorXf& cost,
                     const detail::Ranking& ranking, bool mirrored,
                     const detail::FilterVerdict& verdict, AffineState estimate) const;

  // ---- helpers ----
  // Runs the translation filter around the last estimate (use_translation_filter); false when
  // it gave no response.
  bool detectTranslation(TrackResult* result);
  // translation_filter_weight · (1 − r) for the filter's relative response r at the state's
  // centre, clamped to [−1, 1]; 0 unless the verdict is sure.
  double translationCost(const AffineState& s, const detail::FilterVerdict& verdict) const;
  // Trains the scale or aspect filter from scratch at `at` on the current frame.
  void initShapeFilter(ScaleFilter* filter, const AffineState& at);
  // Clamps a state to the frame so that a drifting estimate stays a valid warp.
  AffineState clampToFrame(const AffineState& s) const;
  // samplePatches on the current frame, each patch flipped left-right when `mirrored`.
  void orientedPatches(const std::vector<AffineState>& states, bool mirrored,
                       Eigen::MatrixXf* patches, cv::Mat* map_buffer = nullptr) const;
  // The L2-RLS scores of one state's patch in the given orientation.
  L2RlsScores scoreState(const AffineState& s, bool mirrored) const;
  void fillResult(const AffineState& estimate, TrackResult* result) const;

  std::mt19937_64 rng_;
  L2RlsModel model_;
  ScaleFilter scale_filter_;                               // use_scale_filter
  ScaleFilter aspect_filter_{ScaleFilter::Axis::kAspect};  // use_aspect_filter
  TranslationFilter translation_filter_;                   // use_translation_filter
  MotionModel motion_;                                     // motion_velocity_share
  // The last answered frame's verdict (SearchPlan::verdict), the next plan's first one.
  detail::FilterVerdict last_verdict_;
  TrackStatus last_status_ = TrackStatus::kNoTarget;      // from the L2-RLS confidence alone
  TrackStatus reported_status_ = TrackStatus::kNoTarget;  // with the filter's PSR as well
  AffineState last_confident_;      // the last estimate with status tracking (recovery_share)
  int frames_since_confident_ = 0;  // frames since last_confident_
  // The current frame: own_frame_ (its buffers reused from frame to frame) or, during a
  // MultiTracker's update, the shared one; shared_maps_ likewise the shared saliency maps.
  detail::ConvertedFrame own_frame_;
  const detail::ConvertedFrame* frame_ = &own_frame_;
  const SaliencySearch* shared_maps_ = nullptr;
  // The model's orientation: true once the target matched it flipped (use_mirror); every patch
  // is then flipped before it is scored or learnt.
  bool mirrored_ = false;
  cv::Mat map_buffer_;       // sampling grid, reused every frame
  Eigen::MatrixXf patches_;  // the particles' patches, reused every frame
  detail::PendingLearning learning_;  // the last answer's model updates, until learn()
  detail::PoolHandle pool_;  // Params::threads; pool() below
  detail::PoolHandle single_;  // size 1: the stages run inline
 public:
  // Set by a MultiTracker that runs its targets side by side on its own pool: each target's
  // stages then run on the thread it was given (the values are those of any pool size).
  bool inline_stages_ = false;

 private:
  detail::WorkPool* pool() const { return inline_stages_ ? single_.get() : pool_.get(); }
};

}  // namespace sht
