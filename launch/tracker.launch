<!-- target_tracker: the yellow-blob tracker (camera image -> target observation and vision state).
     Loads config/tracker.yaml into the node's private namespace; `config` overrides it with another
     file, `nodelet_manager` runs it as a nodelet in that manager instead of as a node; `respawn`
     restarts it when it dies, `required` ends the whole launch when it dies (an including launch file
     turns one of them on). -->
<launch>
  <arg name="config" default="$(find yamabico_rl)/config/tracker.yaml" doc="the tracker's parameters (colour box, blob, vision-state thresholds)"/>
  <arg name="image" default="camera/image_raw" doc="the camera image topic to track on"/>
  <arg name="nodelet_manager" default="" doc="empty: run as a node; else load it as a nodelet into this manager"/>
  <arg name="output" default="screen" doc="where the nodes' output goes: screen or log"/>
  <arg name="respawn" default="false" doc="restart the node when it dies"/>
  <arg name="required" default="false" doc="end the whole launch when the node dies (not with respawn)"/>
  <arg name="save_config_to" default="$(optenv HOME /tmp)/.ros/tracker_tuned.yaml" doc="where ~save_config writes the parameters in effect (a colour box tuned with rqt_reconfigure)"/>

  <node unless="$(eval nodelet_manager != '')" pkg="yamabico_rl" type="target_tracker" name="target_tracker"
        output="$(arg output)" respawn="$(arg respawn)"
        required="$(eval arg('required') and not arg('respawn'))">
    <rosparam command="load" file="$(arg config)"/>
    <param name="save_config_to" value="$(arg save_config_to)"/>
    <remap from="camera/image_raw" to="$(arg image)"/>
  </node>

  <node if="$(eval nodelet_manager != '')" pkg="nodelet" type="nodelet" name="target_tracker"
        args="load yamabico_rl/TargetTrackerNodelet $(arg nodelet_manager)" output="$(arg output)" respawn="$(arg respawn)"
        required="$(eval arg('required') and not arg('respawn'))">
    <rosparam command="load" file="$(arg config)"/>
    <param name="save_config_to" value="$(arg save_config_to)"/>
    <remap from="camera/image_raw" to="$(arg image)"/>
  </node>
</launch>
