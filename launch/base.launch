<!-- yamabico_base: the RS232C driver of the Yamabico's base (docs/PROTOCOL.md). wheel_cmd / cmd_vel in;
     odom (+ tf odom -> base_link), sonar, sonar/range_N and /diagnostics out, exactly as the simulator.
     Loads config/base.yaml into the node's private namespace; port and baud override it.
       roslaunch yamabico_rl base.launch port:=/dev/ttyUSB0 [baud:=115200] -->
<launch>
  <arg name="port" default="/dev/ttyUSB0" doc="serial device (the emulator's symlink with emulate:=true)"/>
  <arg name="baud" default="115200" doc="baud rate, 8N1"/>
  <arg name="config" default="$(find yamabico_rl)/config/base.yaml" doc="the driver's parameters"/>
  <arg name="publish_tf" default="true" doc="publish odom -> base_link (the odometry authority)"/>
  <arg name="output" default="screen" doc="where the nodes' output goes: screen or log"/>
  <arg name="required" default="false" doc="end the whole launch when the driver ends (not with respawn)"/>
  <arg name="respawn" default="false" doc="restart the driver when it dies"/>

  <node pkg="yamabico_rl" type="yamabico_base" name="yamabico_base" output="$(arg output)"
        respawn="$(arg respawn)" required="$(eval arg('required') and not arg('respawn'))">
    <rosparam command="load" file="$(arg config)"/>
    <param name="port" value="$(arg port)"/>
    <param name="baud" value="$(arg baud)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
  </node>
</launch>
