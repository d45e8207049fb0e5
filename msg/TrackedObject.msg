# One target's result of sht_tracker/TrackerNodelet on one frame: on ~track (target 1, one
# per processed frame) and in ~tracks (sht_tracker/TrackedObjectArray, every target).
std_msgs/Header header          # the image's header (stamp and frame_id)
uint32 target_id                # the target: 1 for ~init's (always 1 on ~track), else the id
                                # given to ~add_target

uint8 STATUS_NO_TARGET=0        # not initialised, removed (~stop, ~remove_target), or stopped by a
                                # frame of a new size
uint8 STATUS_TRACKING=1         # confident
uint8 STATUS_LOW_CONFIDENCE=2   # estimate published but doubtful (confidence < low_confidence_threshold)
uint8 STATUS_LOST=3             # confidence < lost_threshold; the models are not updated
uint8 status

uint8 SEARCH_LOCAL_ONLY=0         # global search off: local search around the last estimate
uint8 SEARCH_ACCEPT_CANDIDATE=1   # saliency candidate accepted, local search skipped
uint8 SEARCH_LOCAL_AT_CANDIDATE=2 # local search centred on the best saliency candidate
uint8 SEARCH_LOCAL_AT_LAST=3      # local search centred on the last estimate
uint8 SEARCH_NONE=255             # no search ran: init frame, no target or rejected frame
uint8 search_case

uint32 track_id                 # this target's inits: 1 at the first, +1 at every re-init (also
                                # after ~remove_target or ~stop); 0 before any
bool init_frame                 # true: this frame initialised track_id (state = the init box)
bool retracked                  # true: a second answer for this stamp: a stamped init started on
                                # an older buffered frame and the frames after it were tracked
                                # again with the new target (counted in frames_retracked)
string error                    # empty when the frame was tracked; else why it was rejected
                                # (status and state then hold the last estimate)
string init_error               # non-empty: an init request for this target was rejected (why);
                                # tracking went on as before

float64 confidence              # calibrated L2-RLS confidence of the estimate, in [0, 1]
float64 best_candidate_confidence  # θ* of the saliency candidates (0 if none)
float64 occlusion_ratio         # fraction of the estimate's pixels marked occluded
bool recovery_search            # true: after an unconfident frame, part of the particles searched
                                # around the last confident estimate (parameter recovery_share)
bool mirrored                   # true: the target matched the appearance model flipped left-right,
                                # it has turned round since it was learnt (parameter use_mirror)

AffineState state               # the estimate
geometry_msgs/Point[4] corners  # warped template corners TL, TR, BR, BL (z = 0), pixels
BoundingBox box                 # the state's axis-aligned box (centre, scale·T × scale·aspect·T),
                                # not clipped: what the sequence runner scores
sensor_msgs/RegionOfInterest roi  # box clipped to the image, whole pixels (width 0: outside)
AffineState[] candidates        # saliency candidates of this frame (global search)

string[] stage_names            # per-stage core timings of this frame's answer ...
float64[] stage_ms              # ... in milliseconds ("total" = the answer's core call; the
                                # model updates run after it is published, and their time is
                                # "previous_learn" in the target's next message)
uint8 DEBUG_OVERLAY=1
uint8 DEBUG_SALIENCY=2
uint8 DEBUG_SUPERPIXELS=4
uint8 debug_published           # bits of the debug images computed and published for this frame
                                # (only those with subscribers)

float64 processing_ms           # wall time in the nodelet: decode, the wait for the previous
                                # frame's model updates, track, publish
float64 queue_ms                # wall time from the frame's arrival to the start of its processing

# Counters since start-up. Every received frame is processed (its first answer) or dropped:
# frames_received = frames_processed + frames_dropped, plus one while a frame waits in the slot.
uint32 frames_received
uint32 frames_processed         # frames answered on arrival (their first answer)
uint32 frames_dropped           # arrived while another was processed and replaced by a newer one
uint32 frames_rejected          # bad encoding, empty, wrong size, undecodable (among the answered)
uint32 frames_retracked         # second answers: frames tracked again after a stamped init
                                # (not in frames_processed; the dropped frames it reaches too)
uint32 frames_evicted           # frames taken out of the stamped-init buffer before
                                # ~frame_buffer_size was reached, to stay under ~frame_buffer_bytes
