<!-- The simulation: the Box2D Yamabico simulator, the robot model, the exploration node that drives
     the robot with random wheel commands (the paper's exploration phase), and rviz.
       ./yamabico sim [rviz:=false] [seed:=N] [scenario:=FILE.yaml] [lockstep:=true]
     yamabico_sim        simulator: sonar, camera, odometry, ground truth, world markers, episodes
     robot_state_publisher   base_link -> sonar_N, camera_link from the URDF made of config/sim.yaml
     target_tracker      yellow-blob tracker: camera image -> target/observation (vision state), target/debug_image
     sonar_quantizer     Kohonen map + near-zone code: sonar -> sonar/state (map: the map argument)
     yamabico_explorer   random wheel commands (record_csv:=FILE records the front sonar ranges)
     rviz                config/yamabico_rl.rviz -->
<launch>
  <arg name="rviz" default="true" doc="open rviz"/>
  <arg name="seed" default="1" doc="seeds the scenarios, the sensor noise and the exploration"/>
  <arg name="scenario" default="" doc="scenario YAML file to cycle through; empty: random scenarios"/>
  <arg name="lockstep" default="false" doc="advance one control period per command, as fast as the graph answers"/>
  <arg name="sim_config" default="$(find yamabico_rl)/config/sim.yaml" doc="simulator parameters"/>
  <arg name="max_episodes" default="0" doc="stop after this many episodes (0: never)"/>
  <arg name="record_csv" default="" doc="exploration: write the 7 front sonar ranges of every step here"/>
  <arg name="map" default="$(find yamabico_rl)/config/maps/default_12x8.map" doc="Kohonen map of the sonar quantizer"/>

  <param name="/use_sim_time" value="$(arg lockstep)"/>
  <param name="robot_description" command="$(find yamabico_rl)/scripts/make_urdf.py $(arg sim_config)"/>

  <include file="$(find yamabico_rl)/launch/yamabico_sim.launch">
    <arg name="sim_config" value="$(arg sim_config)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="max_episodes" value="$(arg max_episodes)"/>
  </include>

  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>

  <include file="$(find yamabico_rl)/launch/tracker.launch"/>
  <include file="$(find yamabico_rl)/launch/quantizer.launch">
    <arg name="map_file" value="$(arg map)"/>
  </include>

  <node pkg="yamabico_rl" type="yamabico_explorer" name="yamabico_explorer" output="screen">
    <rosparam command="load" file="$(find yamabico_rl)/config/explorer.yaml"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="record_csv" value="$(arg record_csv)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find yamabico_rl)/config/yamabico_rl.rviz"/>
</launch>
