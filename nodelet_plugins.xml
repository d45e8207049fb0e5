<library path="lib/libsht_tracker_nodelet">
  <class name="sht_tracker/TrackerNodelet" type="sht_tracker::TrackerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      SHT (saliency-guided hierarchical) visual tracker: tracks the box or quadrilateral sent on
      ~init / ~init_roi through the images on "image" (or image/compressed) and publishes
      sht_tracker/TrackedObject on ~track, a polygon and debug images.
    </description>
  </class>
</library>
