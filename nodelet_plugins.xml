<!-- Nodelet versions of the nodes (the same *Ros classes), for zero-copy images in one manager. -->
<library path="lib/libyamabico_tracker_ros">
  <class name="yamabico_rl/TargetTrackerNodelet" type="yamabico_rl::TargetTrackerNodelet" base_class_type="nodelet::Nodelet">
    <description>target_tracker: yellow-blob tracker and the 11 vision states</description>
  </class>
</library>
<library path="lib/libyamabico_sonar_ros">
  <class name="yamabico_rl/SonarQuantizerNodelet" type="yamabico_rl::SonarQuantizerNodelet" base_class_type="nodelet::Nodelet">
    <description>sonar_quantizer: Kohonen map (far zone) and 7-bit code (near zone), 224 sonar states</description>
  </class>
</library>
