<!-- The robot: the learned policy drives the Yamabico over its RS232C link (paper, section 5.2).
       ./yamabico robot [port:=/dev/ttyUSB0] [baud:=115200] [camera_device:=/dev/video0] [policy:=DIR]
                        [mode:=execute|learn] [rviz:=true] [remote_host:=workstation]
       ./yamabico robot emulate:=true      the same graph against the base emulator: no robot needed
     yamabico_base           RS232C driver: wheel_cmd -> the base; odom (+ tf), sonar, sonar/range_N,
                             /diagnostics <- the base (docs/PROTOCOL.md); command watchdog, reconnection
     camera                  the camera node (launch/camera.launch) on camera_device (a V4L device, a
                             video file, a folder of images or an image) -> camera/image_raw and
                             camera/camera_info; when its frames stop, q_policy stops the robot and
                             /diagnostics say why; with emulate:=true the emulator's rendered camera instead
     yamabico_base_emulator  (emulate:=true) the base on a pty, driving the simulated robot: the simulated
                             world's sonar, encoders, camera, ground truth and episode events
     robot_state_publisher   base_link -> sonar_N, camera_link (URDF from config/sim.yaml)
     target_tracker          camera image -> target/observation (vision state)
     sonar_quantizer         sonar -> sonar/state, on the policy's Kohonen map
     q_policy                mode execute (greedy over the policy's Q table) or learn (from the policy);
                             pairs observation and sonar state within sync_tolerance (real time)
     rviz                    (rviz:=true) config/yamabico_rl.rviz
     With remote_host:=HOST the tracker, quantizer and policy run on that workstation (a ROS <machine>, as
     the paper ran image processing and learning beside the robot): HOST must reach this master, have the
     package installed at the same path (the default remote_env_loader, scripts/yamabico_env_loader,
     sources that workspace's setup.bash there), and accept ssh logins from here as remote_user. -->
<launch>
  <arg name="emulate" default="false" doc="run against yamabico_base_emulator instead of the robot"/>
  <arg name="port" default="/dev/ttyUSB0" doc="the base's serial device (ignored with emulate:=true)"/>
  <arg name="baud" default="115200" doc="baud rate, 8N1"/>
  <arg name="camera_device" default="/dev/video0" doc="camera: a V4L device (/dev/videoN or N), a video file, a folder of images or an image"/>
  <arg name="camera_rate" default="5" doc="[Hz] camera frames = decisions: 1 / control_period of the policy's training (sim.yaml)"/>
  <arg name="camera_loop" default="true" doc="a video file or folder: start again at the end (false: the frames stop, and so does the robot)"/>
  <arg name="camera_info_url" default="" doc="the camera's calibration (file:///path.yaml); empty: the nominal 60 deg pinhole"/>
  <arg name="tracker_config" default="$(find yamabico_rl)/config/tracker.yaml" doc="the tracker's parameters, e.g. the tracker_calibrated.yaml of ./yamabico track --calibrate"/>
  <arg name="policy" default="$(find yamabico_rl)/config/policies/default" doc="policy directory of either kind (./yamabico train [--learner deep] --out DIR; the default is the deep policy, config/policies/paper the paper's table); none: learn mode from an all-zero table on map (or the default map)"/>
  <arg name="mode" default="execute" doc="execute (greedy) or learn (Boltzmann + Q update, from a table policy: policy:=$(find yamabico_rl)/config/policies/paper or none; a deep policy does not learn online)"/>
  <arg name="save_dir" default="" doc="learn mode: where the table is saved"/>
  <arg name="max_episodes" default="0" doc="learn mode: stop (and save) after this many episodes (0: train.yaml's)"/>
  <arg name="profile" default="" doc="a profile of config/profiles/ laid over the emulated world (its sim.yaml) and, in learn mode, the learning parameters (its train.yaml); continue: learning continued from a policy; empty: none"/>
  <arg name="with_policy" default="true" doc="false: no q_policy (drive wheel_cmd / cmd_vel yourself)"/>
  <arg name="sync_tolerance" default="0.15" doc="[s] q_policy pairs observation and sonar state within this"/>
  <arg name="map" default="" doc="the quantizer's map; empty: the policy's, else the shipped default"/>
  <arg name="default_map" default="$(find yamabico_rl)/config/maps/default_12x8.map" doc="the map used when neither map nor a policy names one"/>
  <arg name="seed" default="1" doc="seeds the policy's sampling (and the emulator's world)"/>
  <arg name="rviz" default="false" doc="open rviz"/>
  <arg name="remote_host" default="" doc="run tracker, quantizer and policy on this host (empty: here)"/>
  <arg name="remote_user" default="$(optenv USER root)" doc="user on remote_host"/>
  <arg name="remote_env_loader" default="$(optenv ROS_ENV_LOADER)" doc="environment script on remote_host; empty: scripts/yamabico_env_loader (this workspace's setup.bash, at the same path there)"/>
  <arg name="env_loader_used" value="$(eval remote_env_loader or (find('yamabico_rl') + '/scripts/yamabico_env_loader'))"/>
  <arg name="emulator_link" default="/tmp/yamabico_base" doc="emulate:=true: the emulator's pty symlink"/>
  <arg name="scenario" default="" doc="emulate:=true: scenario YAML to cycle through; empty: random"/>
  <arg name="sim_config" default="$(find yamabico_rl)/config/sim.yaml" doc="robot geometry (URDF), the emulated world, and in learn mode the world the saved policy records"/>
  <arg name="output" default="screen" doc="where the nodes' output goes: screen or log"/>
  <arg name="policy_used" value="$(eval '' if policy == 'none' else policy)"/>

  <param name="/use_sim_time" value="false"/>
  <param name="robot_description" command="rosrun yamabico_rl yamabico_urdf $(arg sim_config)"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>

  <!-- The base: the robot on `port`, or the emulator's pseudo-terminal. -->
  <include if="$(arg emulate)" file="$(find yamabico_rl)/launch/base_emulator.launch">
    <arg name="link" value="$(arg emulator_link)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="sim_config" value="$(arg sim_config)"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="camera_rate" value="$(arg camera_rate)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
  <include file="$(find yamabico_rl)/launch/base.launch">
    <arg name="port" value="$(eval emulator_link if emulate else port)"/>
    <arg name="baud" value="$(arg baud)"/>
    <arg name="output" value="$(arg output)"/>
  </include>

  <!-- The camera on the robot: a V4L device, or a recorded video or folder of images to replay. -->
  <include unless="$(arg emulate)" file="$(find yamabico_rl)/launch/camera.launch">
    <arg name="source" value="$(arg camera_device)"/>
    <arg name="rate" value="$(arg camera_rate)"/>
    <arg name="loop" value="$(arg camera_loop)"/>
    <arg name="camera_info_url" value="$(arg camera_info_url)"/>
    <arg name="output" value="$(arg output)"/>
  </include>

  <!-- Perception and policy: here, or on remote_host. -->
  <group>
    <machine if="$(eval remote_host != '')" name="workstation" address="$(arg remote_host)" user="$(arg remote_user)"
             env-loader="$(arg env_loader_used)" default="true"/>
    <include file="$(find yamabico_rl)/launch/tracker.launch">
      <arg name="config" value="$(arg tracker_config)"/>
      <arg name="output" value="$(arg output)"/>
    </include>
    <node pkg="yamabico_rl" type="sonar_quantizer" name="sonar_quantizer" output="$(arg output)" required="true">
      <rosparam command="load" file="$(find yamabico_rl)/config/quantizer.yaml"/>
      <!-- map:= if given, else the map the policy names (read by the node), else the default map -->
      <param name="policy" value="$(eval policy_used if (with_policy and policy_used and not map) else '')"/>
      <param name="map_file" value="$(eval map if map else ('' if (with_policy and policy_used) else default_map))"/>
    </node>
    <group if="$(arg with_policy)">
      <include file="$(find yamabico_rl)/launch/q_policy.launch">
        <arg name="mode" value="$(arg mode)"/>
        <arg name="policy" value="$(arg policy_used)"/>
        <arg name="map" value="$(eval map if map else ('' if policy_used else default_map))"/>
        <arg name="save_dir" value="$(arg save_dir)"/>
        <arg name="max_episodes" value="$(arg max_episodes)"/>
        <arg name="sim_config" value="$(eval sim_config if mode == 'learn' else '')"/>
        <arg name="profile" value="$(arg profile)"/>
        <arg name="seed" value="$(arg seed)"/>
        <arg name="output" value="$(arg output)"/>
      </include>
      <!-- real time: the camera and the sonar are separate streams (after the include: overrides policy.yaml) -->
      <param name="q_policy/sync_tolerance" value="$(arg sync_tolerance)"/>
    </group>
  </group>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find yamabico_rl)/config/yamabico_rl.rviz"/>
</launch>
