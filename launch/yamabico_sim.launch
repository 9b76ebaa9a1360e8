<!-- The simulator node alone: loads config/sim.yaml (the simulator) and config/sim_node.yaml (the node)
     into its private namespace. Included by sim.launch and the rostests. Without respawn the node is
     required (its end ends the launch) when max_episodes is set, or when `required` is true. -->
<launch>
  <arg name="sim_config" default="$(find yamabico_rl)/config/sim.yaml" doc="simulator parameters (loaded with config/sim_node.yaml, the node's own)"/>
  <arg name="profile" default="" doc="a profile of config/profiles/ whose sim.yaml is laid over sim_config (paper: the paper's simulated sonar); empty: none"/>
  <arg name="seed" default="1" doc="seeds the scenarios and the sensor noise"/>
  <arg name="scenario" default="" doc="scenario YAML file to cycle through; empty: random scenarios"/>
  <arg name="lockstep" default="false" doc="advance one control period per wheel command (publishes /clock)"/>
  <arg name="max_episodes" default="0" doc="stop after this many episodes (0: never)"/>
  <arg name="output" default="screen" doc="where the nodes' output goes: screen or log"/>
  <arg name="respawn" default="false" doc="restart the node when it dies"/>
  <arg name="required" default="false" doc="end the whole launch when the node dies (not with respawn; implied by max_episodes)"/>

  <node pkg="yamabico_rl" type="yamabico_sim" name="yamabico_sim" output="$(arg output)"
        respawn="$(arg respawn)" required="$(eval not arg('respawn') and (arg('required') or arg('max_episodes') != 0))">
    <rosparam command="load" file="$(arg sim_config)"/>
    <rosparam if="$(eval profile != '')" command="load" file="$(find yamabico_rl)/config/profiles/$(arg profile)/sim.yaml"/>
    <rosparam command="load" file="$(find yamabico_rl)/config/sim_node.yaml"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="scenario_file" value="$(arg scenario)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="max_episodes" value="$(arg max_episodes)"/>
  </node>
</launch>
