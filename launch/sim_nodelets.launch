<!-- The simulated control loop in real time: yamabico_sim, target_tracker, sonar_quantizer and
     q_policy (execute mode), as four nodes or as four nodelets in one manager (nodelets:=true: the
     camera image goes from the simulator to the tracker without a copy). Used by
     `./yamabico bench ros` (camera stamp -> wheel command latency, on /diagnostics from q_policy).
       roslaunch yamabico_rl sim_nodelets.launch [nodelets:=true] [rate:=30] [width:=640 height:=480]
                 [policy:=DIR map:=DIR/som_*.map]
     The simulator publishes sonar and camera of one instant with one stamp (camera_rate = sensor_rate
     = rate); q_policy pairs them within sync_tolerance and counts the control periods (1 / rate)
     without a fresh state (on_missing_state: stop or hold). Headless: no rviz, no robot model. -->
<launch>
  <arg name="nodelets" default="true" doc="run the four as nodelets in one manager (else as nodes)"/>
  <arg name="manager" default="yamabico_manager" doc="name of the nodelet manager"/>
  <arg name="manager_threads" default="4" doc="worker threads of the manager"/>
  <arg name="rate" default="30" doc="[Hz] camera and sonar rate (one stamp for both)"/>
  <arg name="width" default="640" doc="[px] camera image width"/>
  <arg name="height" default="480" doc="[px] camera image height"/>
  <arg name="seed" default="1" doc="seeds the scenarios, the sensor noise and execute-mode tie breaking"/>
  <arg name="sim_config" default="$(find yamabico_rl)/config/sim.yaml" doc="simulator parameters"/>
  <arg name="policy" default="$(find yamabico_rl)/config/policies/default" doc="policy directory of either kind (execute mode; default: the deep policy)"/>
  <arg name="map" default="" doc="the quantizer's map; empty: the one the policy names (its som_*.map)"/>
  <arg name="sync_tolerance" default="0.01" doc="[s] q_policy pairs halves this close (the simulator stamps both alike)"/>
  <arg name="on_missing_state" default="stop" doc="q_policy, a period without a fresh state: stop or hold"/>
  <arg name="latency_window" default="1000" doc="commands over which q_policy takes the latency percentiles"/>
  <arg name="output" default="screen" doc="where the nodes' output goes: screen or log"/>

  <param name="/use_sim_time" value="false"/>

  <node if="$(arg nodelets)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="$(arg output)">
    <param name="num_worker_threads" value="$(arg manager_threads)"/>
  </node>

  <!-- yamabico_sim -->
  <node pkg="$(eval 'nodelet' if nodelets else 'yamabico_rl')" type="$(eval 'nodelet' if nodelets else 'yamabico_sim')"
        name="yamabico_sim" output="$(arg output)"
        args="$(eval ('load yamabico_rl/YamabicoSimNodelet ' + manager) if nodelets else '')">
    <rosparam command="load" file="$(arg sim_config)"/>
    <rosparam command="load" file="$(find yamabico_rl)/config/sim_node.yaml"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="lockstep" value="false"/>
    <param name="sensor_rate" value="$(arg rate)"/>
    <param name="camera_rate" value="$(arg rate)"/>
    <param name="camera/width" value="$(arg width)"/>
    <param name="camera/height" value="$(arg height)"/>
  </node>

  <!-- target_tracker -->
  <node pkg="$(eval 'nodelet' if nodelets else 'yamabico_rl')" type="$(eval 'nodelet' if nodelets else 'target_tracker')"
        name="target_tracker" output="$(arg output)"
        args="$(eval ('load yamabico_rl/TargetTrackerNodelet ' + manager) if nodelets else '')">
    <rosparam command="load" file="$(find yamabico_rl)/config/tracker.yaml"/>
  </node>

  <!-- sonar_quantizer -->
  <node pkg="$(eval 'nodelet' if nodelets else 'yamabico_rl')" type="$(eval 'nodelet' if nodelets else 'sonar_quantizer')"
        name="sonar_quantizer" output="$(arg output)"
        args="$(eval ('load yamabico_rl/SonarQuantizerNodelet ' + manager) if nodelets else '')">
    <rosparam command="load" file="$(find yamabico_rl)/config/quantizer.yaml"/>
    <param name="policy" value="$(eval '' if map else policy)"/>
    <param name="map_file" value="$(arg map)"/>
  </node>

  <!-- q_policy -->
  <node pkg="$(eval 'nodelet' if nodelets else 'yamabico_rl')" type="$(eval 'nodelet' if nodelets else 'q_policy')"
        name="q_policy" output="$(arg output)"
        args="$(eval ('load yamabico_rl/QPolicyNodelet ' + manager) if nodelets else '')">
    <rosparam command="load" file="$(find yamabico_rl)/config/policy.yaml"/>
    <param name="mode" value="execute"/>
    <param name="policy" value="$(arg policy)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="tracker_config" value="$(find yamabico_rl)/config/tracker.yaml"/>
    <param name="sync_tolerance" value="$(arg sync_tolerance)"/>
    <param name="control_period" value="$(eval 1.0 / float(rate))"/>
    <param name="on_missing_state" value="$(arg on_missing_state)"/>
    <param name="latency_window" value="$(arg latency_window)"/>
    <param name="min_rate" value="$(eval 0.5 * float(rate))"/>
  </node>
</launch>
