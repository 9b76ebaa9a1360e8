<!-- Learning through the ROS graph with the simulator in lockstep (one control period per command,
     as fast as the graph answers; /use_sim_time true):
       roslaunch yamabico_rl train.launch save_dir:=DIR [seed:=1] [policy:=START_DIR] [map:=FILE]
                                          [max_episodes:=1000] [rviz:=false]
     yamabico_sim            lockstep, auto reset; episode e's random scenario is drawn from the seed
                             exactly as the in-process trainer draws it
     robot_state_publisher   base_link -> sonar_N, camera_link (URDF from config/sim.yaml)
     target_tracker          camera image -> target/observation
     sonar_quantizer         sonar -> sonar/state, on the map of the start policy, or map:=FILE, or the
                             shipped default map
     q_policy                mode learn: Boltzmann + Q update from the start policy or from zero;
                             saves to save_dir every save_period, when done (max_episodes or above
                             target_success over the window) and at shutdown; the launch ends with it
     rviz                    (rviz:=true) config/yamabico_rl.rviz
     With the same seed, the same episodes and lem/enabled false, the table is the one
     learning::learn computes in one process on the same map (test/ros/train_equivalence.test). -->
<launch>
  <arg name="seed" default="1" doc="seeds the scenarios and the action sampling"/>
  <arg name="policy" default="" doc="policy directory to start from; empty: an all-zero table"/>
  <arg name="save_dir" doc="the policy directory to write"/>
  <arg name="map" default="" doc="the quantizer's map; empty: the start policy's, else the shipped default"/>
  <arg name="default_map" default="$(find yamabico_rl)/config/maps/default_12x8.map" doc="the map used when neither map nor a policy names one"/>
  <arg name="max_episodes" default="1000" doc="stop after this many episodes"/>
  <arg name="rviz" default="false" doc="open rviz"/>
  <arg name="sim_config" default="$(find yamabico_rl)/config/sim.yaml" doc="simulator parameters"/>
  <arg name="train_config" default="$(find yamabico_rl)/config/train.yaml" doc="learning parameters"/>
  <arg name="profile" default="" doc="a profile of config/profiles/ whose sim.yaml and train.yaml are laid over sim_config and train_config (paper: the paper's simulated sonar); empty: none"/>
  <arg name="output" default="screen" doc="where the nodes' output goes: screen or log"/>
  <arg name="required" default="true" doc="end the launch when q_policy is done"/>

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" command="rosrun yamabico_rl yamabico_urdf $(arg sim_config)"/>

  <include file="$(find yamabico_rl)/launch/yamabico_sim.launch">
    <arg name="sim_config" value="$(arg sim_config)"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="lockstep" value="true"/>
    <arg name="output" value="$(arg output)"/>
  </include>

  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>

  <include file="$(find yamabico_rl)/launch/tracker.launch">
    <arg name="output" value="$(arg output)"/>
  </include>

  <!-- (as launch/quantizer.launch does; not included: its header comment is not well-formed XML) -->
  <node pkg="yamabico_rl" type="sonar_quantizer" name="sonar_quantizer" output="$(arg output)" required="true">
    <rosparam command="load" file="$(find yamabico_rl)/config/quantizer.yaml"/>
    <!-- map:= if given, else the map the start policy names (read by the node), else the default map -->
    <param name="policy" value="$(eval policy if (policy and not map) else '')"/>
    <param name="map_file" value="$(eval map if map else ('' if policy else default_map))"/>
  </node>

  <include file="$(find yamabico_rl)/launch/q_policy.launch">
    <arg name="mode" value="learn"/>
    <arg name="policy" value="$(arg policy)"/>
    <arg name="map" value="$(eval map if map else ('' if policy else default_map))"/>
    <arg name="save_dir" value="$(arg save_dir)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="max_episodes" value="$(arg max_episodes)"/>
    <arg name="train_config" value="$(arg train_config)"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="sim_config" value="$(arg sim_config)"/>
    <arg name="output" value="$(arg output)"/>
    <arg name="required" value="$(arg required)"/>
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find yamabico_rl)/config/yamabico_rl.rviz"/>
</launch>
