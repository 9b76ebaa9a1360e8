<!-- camera: frames from a V4L device, a video file, a folder of images or an image, published as
     camera/image_raw and camera/camera_info (include/yamabico_rl/ros/camera_ros.h). Loads
     config/camera.yaml into the node's private namespace; the arguments override its main keys. -->
<launch>
  <arg name="config" default="$(find yamabico_rl)/config/camera.yaml" doc="the camera's parameters"/>
  <arg name="source" default="/dev/video0" doc="/dev/videoN or N, a video file, a folder of images or an image"/>
  <arg name="rate" default="5" doc="[Hz] frames published (files and folders are read at this pace)"/>
  <arg name="loop" default="true" doc="files and folders: start again at the end (false: stop after the last frame)"/>
  <arg name="camera_info_url" default="" doc="calibration file (file:///path.yaml); empty: the nominal 60 deg pinhole"/>
  <arg name="output" default="screen" doc="where the node's output goes: screen or log"/>
  <arg name="respawn" default="false" doc="restart the node when it dies"/>

  <node pkg="yamabico_rl" type="yamabico_camera" name="camera" output="$(arg output)" respawn="$(arg respawn)">
    <rosparam command="load" file="$(arg config)"/>
    <param name="source" value="$(arg source)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="loop" value="$(arg loop)"/>
    <param name="camera_info_url" value="$(arg camera_info_url)"/>
  </node>
</launch>
