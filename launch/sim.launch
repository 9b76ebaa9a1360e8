<!-- The simulation: the Box2D Yamabico simulator, the robot model, perception, the learned policy
     that drives the robot (or, with controller:=explorer, random wheel commands: the paper's
     exploration phase), and rviz.
       ./yamabico sim [rviz:=false] [seed:=N] [scenario:=FILE.yaml] [lockstep:=true] [policy:=DIR]
                      [controller:=policy|explorer] [respawn:=true]
     yamabico_sim        simulator: sonar, camera, odometry, ground truth, world markers, episodes
     robot_state_publisher   base_link -> sonar_N, camera_link from the URDF made of config/sim.yaml
     target_tracker      yellow-blob tracker: camera image -> target/observation (vision state), target/debug_image
     sonar_quantizer     Kohonen map + near-zone code: sonar -> sonar/state (on the policy's map)
     q_policy            (controller:=policy) greedy over the policy's Q table: state -> wheel_cmd
     yamabico_explorer   (controller:=explorer) random wheel commands (record_csv:=FILE records the
                         front sonar ranges; the quantizer then runs on the map argument)
     With respawn:=true (the default) a node that dies is restarted and the system carries on; the
     simulator stops the robot while no wheel command comes (cmd_timeout). With respawn:=false every
     node but rviz is required: one that dies ends the launch.
     rviz                config/yamabico_rl.rviz -->
<launch>
  <arg name="rviz" default="true" doc="open rviz"/>
  <arg name="seed" default="1" doc="seeds the scenarios, the sensor noise and the exploration"/>
  <arg name="scenario" default="" doc="scenario YAML file to cycle through; empty: random scenarios"/>
  <arg name="lockstep" default="false" doc="advance one control period per command, as fast as the graph answers"/>
  <arg name="sim_config" default="$(find yamabico_rl)/config/sim.yaml" doc="simulator parameters"/>
  <arg name="profile" default="" doc="a profile of config/profiles/ laid over the simulator's parameters (paper: the paper's simulated sonar); empty: the realistic simulator"/>
  <arg name="max_episodes" default="0" doc="stop after this many episodes (0: never)"/>
  <arg name="record_csv" default="" doc="exploration: write the 7 front sonar ranges of every step here"/>
  <arg name="controller" default="policy" doc="policy: q_policy drives the robot; explorer: random wheel commands"/>
  <arg name="policy" default="$(find yamabico_rl)/config/policies/default" doc="policy directory of either kind (./yamabico train [--learner deep] --out DIR); the default is the deep policy, config/policies/paper the paper's table"/>
  <arg name="map" default="$(find yamabico_rl)/config/maps/default_12x8.map" doc="the quantizer's map with controller:=explorer"/>
  <arg name="respawn" default="true" doc="restart a node that dies (false: a dying node ends the launch)"/>
  <arg name="with_policy" value="$(eval controller == 'policy')"/>

  <param name="/use_sim_time" value="$(arg lockstep)"/>
  <param name="robot_description" command="rosrun yamabico_rl yamabico_urdf $(arg sim_config)"/>

  <include file="$(find yamabico_rl)/launch/yamabico_sim.launch">
    <arg name="sim_config" value="$(arg sim_config)"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="max_episodes" value="$(arg max_episodes)"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="required" value="$(eval not arg('respawn'))"/>
  </include>

  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher" respawn="$(arg respawn)"
        required="$(eval not arg('respawn'))"/>

  <include file="$(find yamabico_rl)/launch/tracker.launch">
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="required" value="$(eval not arg('respawn'))"/>
  </include>
  <!-- the quantizer runs the map the policy was made with (the policy names it), or map:= for the explorer -->
  <include file="$(find yamabico_rl)/launch/quantizer.launch">
    <arg name="policy" value="$(eval policy if with_policy else '')"/>
    <arg name="map_file" value="$(eval '' if with_policy else map)"/>
    <arg name="respawn" value="$(arg respawn)"/>
  </include>

  <include if="$(arg with_policy)" file="$(find yamabico_rl)/launch/q_policy.launch">
    <arg name="mode" value="execute"/>
    <arg name="policy" value="$(arg policy)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="required" value="$(eval not arg('respawn'))"/>
  </include>

  <node unless="$(arg with_policy)" pkg="yamabico_rl" type="yamabico_explorer" name="yamabico_explorer" output="screen"
        respawn="$(arg respawn)" respawn_delay="1" required="$(eval not arg('respawn'))">
    <rosparam command="load" file="$(find yamabico_rl)/config/explorer.yaml"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="sim_config" value="$(arg sim_config)"/>
    <param name="record_csv" value="$(arg record_csv)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find yamabico_rl)/config/yamabico_rl.rviz"/>
</launch>
