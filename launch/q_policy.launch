<!-- q_policy: the target observation (target/observation) and the sonar state (sonar/state),
     paired by stamp, make one of 11 x (map nodes + 128) states; the node publishes wheel_cmd, greedy
     over a learned table (mode execute) or learning (mode learn: Boltzmann sampling + Q update, from
     a policy or from zero), and q_policy/status, q_policy/marker, /diagnostics.
     Parameters: config/policy.yaml; in learn mode also config/train.yaml (seed, max_episodes, window,
     target_success, learning/...). Topics and ordering rules: include/yamabico_rl/ros/policy_ros.h.
     On hardware, remap `episode` to the node that reports success (and set sync_tolerance).
     respawn:=true restarts the node when it dies; in learn mode the restarted node resumes from the
     table it last saved in save_dir (scripts/q_policy_resume; saved every save_period seconds). -->
<launch>
  <arg name="mode" default="execute" doc="execute (greedy) or learn"/>
  <arg name="policy" default="$(find yamabico_rl)/config/policies/default" doc="policy directory of either kind (default: the deep policy; config/policies/paper: the paper's table); empty: learn from zero"/>
  <arg name="map" default="" doc="the quantizer's map file (required with policy:=''; else checked against the policy's)"/>
  <arg name="save_dir" default="" doc="learn mode: where the table is saved"/>
  <arg name="seed" default="1" doc="seeds the per-episode action sampling (and execute-mode tie breaking)"/>
  <arg name="max_episodes" default="0" doc="learn mode: stop after this many episodes (0: train.yaml's value)"/>
  <arg name="config" default="$(find yamabico_rl)/config/policy.yaml" doc="the node's parameters"/>
  <arg name="train_config" default="$(find yamabico_rl)/config/train.yaml" doc="learn mode: the learning parameters"/>
  <arg name="profile" default="" doc="learn mode: a profile of config/profiles/ whose train.yaml is laid over train_config (and sim.yaml over sim_config); empty: none"/>
  <arg name="sim_config" default="" doc="learn mode: the simulator the graph learns in, recorded in the saved policy; empty: the start policy's record"/>
  <arg name="tracker_config" default="$(find yamabico_rl)/config/tracker.yaml" doc="the tracker's parameters (lost side)"/>
  <arg name="output" default="screen" doc="where the nodes' output goes: screen or log"/>
  <arg name="required" default="false" doc="end the whole launch when the node ends (learn: when done; not with respawn)"/>
  <arg name="respawn" default="false" doc="restart the node when it dies; learn mode: from the table last saved in save_dir"/>
  <arg name="respawn_delay" default="0" doc="[s] wait this long before restarting the node"/>
  <arg name="save_period" default="" doc="learn mode: [s] between saves (empty: config's save_period)"/>

  <node pkg="yamabico_rl" type="q_policy" name="q_policy" output="$(arg output)"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)" required="$(eval arg('required') and not arg('respawn'))"
        launch-prefix="$(eval (find('yamabico_rl') + '/scripts/q_policy_resume ' + save_dir) if (respawn and mode == 'learn' and save_dir != '') else '')">
    <rosparam command="load" file="$(arg config)"/>
    <rosparam if="$(eval mode == 'learn')" command="load" file="$(arg train_config)"/>
    <rosparam if="$(eval mode == 'learn' and profile != '')" command="load" file="$(find yamabico_rl)/config/profiles/$(arg profile)/train.yaml"/>
    <!-- the simulator node draws full-task scenarios: easy missions are the in-process trainer's -->
    <param if="$(eval mode == 'learn')" name="lem/enabled" value="false"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="policy" value="$(arg policy)"/>
    <param name="map_file" value="$(arg map)"/>
    <param name="save_dir" value="$(arg save_dir)"/>
    <param if="$(eval save_period != '')" name="save_period" value="$(arg save_period)"/>
    <param name="seed" value="$(arg seed)"/>
    <param if="$(eval max_episodes != 0)" name="max_episodes" value="$(arg max_episodes)"/>
    <param name="tracker_config" value="$(arg tracker_config)"/>
    <param name="config_dir" value="$(find yamabico_rl)/config"/>
    <param name="profile" value="$(arg profile)"/>
    <param name="sim_config" value="$(arg sim_config)"/>
  </node>
</launch>
