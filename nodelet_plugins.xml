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
<library path="lib/libyamabico_sim_ros">
  <class name="yamabico_rl/YamabicoSimNodelet" type="yamabico_rl::YamabicoSimNodelet" base_class_type="nodelet::Nodelet">
    <description>yamabico_sim: the Box2D simulator (sonar, camera, odometry, episodes; real time or lockstep)</description>
  </class>
</library>
<library path="lib/libyamabico_policy_ros">
  <class name="yamabico_rl/QPolicyNodelet" type="yamabico_rl::QPolicyNodelet" base_class_type="nodelet::Nodelet">
    <description>q_policy: vision + sonar state to wheel commands by a Q table (execute or learn)</description>
  </class>
</library>
