<!-- target_tracker: the yellow-blob tracker (camera image -> target observation and vision state).
     Loads config/tracker.yaml into the node's private namespace; `config` overrides it with another
     file, `nodelet_manager` runs it as a nodelet in that manager instead of as a node; `respawn`
     restarts it when it dies (an including launch file turns it on). -->
<launch>
  <arg name="config" default="$(find yamabico_rl)/config/tracker.yaml"/>
  <arg name="image" default="camera/image_raw"/>
  <arg name="nodelet_manager" default=""/>
  <arg name="output" default="screen"/>
  <arg name="respawn" default="false" doc="restart the node when it dies"/>
  <arg name="required" default="false" doc="end the whole launch when the node dies (not with respawn)"/>

  <node unless="$(eval nodelet_manager != '')" pkg="yamabico_rl" type="target_tracker" name="target_tracker"
        output="$(arg output)" respawn="$(arg respawn)"
        required="$(eval arg('required') and not arg('respawn'))">
    <rosparam command="load" file="$(arg config)"/>
    <remap from="camera/image_raw" to="$(arg image)"/>
  </node>

  <node if="$(eval nodelet_manager != '')" pkg="nodelet" type="nodelet" name="target_tracker"
        args="load yamabico_rl/TargetTrackerNodelet $(arg nodelet_manager)" output="$(arg output)" respawn="$(arg respawn)"
        required="$(eval arg('required') and not arg('respawn'))">
    <rosparam command="load" file="$(arg config)"/>
    <remap from="camera/image_raw" to="$(arg image)"/>
  </node>
</launch>
