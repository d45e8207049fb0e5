# Every target of sht_tracker/TrackerNodelet on one frame (topic ~tracks): one message per
# processed frame, and one more per frame tracked again after a stamped init.
std_msgs/Header header          # the image's header (stamp and frame_id)
TrackedObject[] objects         # one per target, in increasing target_id order (none without a
                                # target); a target stopped by a frame of a new size stays here,
                                # status NO_TARGET, until it is re-initialised or removed
bool retracked                  # true: a second answer for this stamp after a stamped init (~init
                                # or ~add_target); `objects` then holds only the re-initialised target
string init_error               # non-empty: init requests rejected since the previous first
                                # answer, "target <id>: <why>" joined by "; " (a request for a
                                # tracked target also puts its reason in that object's init_error)
string remove_error             # non-empty: ~remove_target requests for ids that were not tracked
                                # since the previous first answer, joined by "; "
