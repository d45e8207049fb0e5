# A request on ~add_target of sht_tracker/TrackerNodelet: start target `id`, or re-initialise it
# when it is tracked already (the other targets go on as they are).
std_msgs/Header header          # stamp: the frame the polygon was drawn on, found in the frame
                                # buffer as ~init's stamp is (the frames after it are tracked
                                # again for this target only); zero: the next frame received
uint32 id                       # target id, 1 or more; 1 is the target of ~init and ~track
geometry_msgs/Polygon polygon   # 2 points: opposite corners of the box (any order); 4 points:
                                # the corners TL, TR, BR, BL of a quadrilateral (pixels, z ignored)
