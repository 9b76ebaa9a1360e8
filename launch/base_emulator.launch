<!-- yamabico_base_emulator: a Yamabico base on a pseudo-terminal (docs/PROTOCOL.md) driving the core
     simulator's robot in real time; the driver connects to its symlink `link` as to the real device.
     It also publishes what the robot's other hardware would: the simulated camera (camera/image_raw),
     ground_truth, world_markers, scenario and episode events, and tf map -> odom.
     Loads config/sim.yaml (the world) and config/base_emulator.yaml (the base) into its private namespace.
       roslaunch yamabico_rl base_emulator.launch [link:=/tmp/yamabico_base] [seed:=1] [scenario:=FILE] -->
<launch>
  <arg name="link" default="/tmp/yamabico_base" doc="symlink to the pseudo-terminal (the driver's port)"/>
  <arg name="seed" default="1" doc="seeds the scenarios, the sensor noise and the fault injection"/>
  <arg name="scenario" default="" doc="scenario YAML file to cycle through; empty: random scenarios"/>
  <arg name="sim_config" default="$(find yamabico_rl)/config/sim.yaml" doc="the simulated world"/>
  <arg name="profile" default="" doc="a profile of config/profiles/ whose sim.yaml is laid over sim_config; empty: none"/>
  <arg name="config" default="$(find yamabico_rl)/config/base_emulator.yaml" doc="the emulated base"/>
  <arg name="publish_camera" default="true" doc="publish the simulated camera image"/>
  <arg name="camera_rate" default="10" doc="[Hz] camera frames"/>
  <arg name="output" default="screen" doc="where the nodes' output goes: screen or log"/>

  <node pkg="yamabico_rl" type="yamabico_base_emulator" name="yamabico_base_emulator" output="$(arg output)">
    <rosparam command="load" file="$(arg sim_config)"/>
    <rosparam if="$(eval profile != '')" command="load" file="$(find yamabico_rl)/config/profiles/$(arg profile)/sim.yaml"/>
    <rosparam command="load" file="$(arg config)"/>
    <param name="link" value="$(arg link)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="scenario_file" value="$(arg scenario)"/>
    <param name="publish_camera" value="$(arg publish_camera)"/>
    <param name="camera_rate" value="$(arg camera_rate)"/>
  </node>
</launch>
