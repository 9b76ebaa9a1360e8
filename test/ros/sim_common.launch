<!-- Shared by the simulator rostests: the simulator node with the shipped config, overridable. -->
<launch>
  <arg name="lockstep" default="false"/>
  <arg name="scenario" default=""/>
  <param name="/use_sim_time" value="false"/>
  <include file="$(find yamabico_rl)/launch/yamabico_sim.launch">
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="output" value="log"/>
  </include>
</launch>
