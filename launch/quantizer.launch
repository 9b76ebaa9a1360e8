<?xml version="1.0"?>
<!-- sonar_quantizer: the 7 front sonar ranges (topic sonar, yamabico_rl/SonarArray) to one of
     nodes + 128 sonar states (topic sonar/state, yamabico_rl/SonarState): the Kohonen map's winner
     in the far zone, a 7-bit occupied code in the near zone (paper section 4.2.2).
     Parameters: config/quantizer.yaml; a policy directory (the node runs the map it names) or a map
     file (make one with `./yamabico som train` on exploration data; see docs/SOM.md). Without respawn the node is required
     (its death ends the launch); respawn:=true restarts it instead. -->
<launch>
  <arg name="policy" default="" doc="policy directory: run the Kohonen map it was made with"/>
  <arg name="map_file" default="" doc="Kohonen map file written by yamabico som train (without a policy)"/>
  <arg name="config" default="$(find yamabico_rl)/config/quantizer.yaml" doc="the quantizer's parameters"/>
  <arg name="nodelet" default="false" doc="run as a nodelet in the manager given by 'manager'"/>
  <arg name="manager" default="yamabico_manager" doc="nodelet:=true: the nodelet manager to load it into"/>
  <arg name="respawn" default="false" doc="restart the node when it dies (instead of ending the launch)"/>

  <group unless="$(arg nodelet)">
    <node pkg="yamabico_rl" type="sonar_quantizer" name="sonar_quantizer" output="screen"
          respawn="$(arg respawn)" required="$(eval not arg('respawn'))">
      <rosparam command="load" file="$(arg config)"/>
      <param name="policy" value="$(arg policy)"/>
      <param name="map_file" value="$(arg map_file)"/>
    </node>
  </group>
  <group if="$(arg nodelet)">
    <node pkg="nodelet" type="nodelet" name="sonar_quantizer" output="screen"
          args="load yamabico_rl/SonarQuantizerNodelet $(arg manager)" respawn="$(arg respawn)">
      <rosparam command="load" file="$(arg config)"/>
      <param name="policy" value="$(arg policy)"/>
      <param name="map_file" value="$(arg map_file)"/>
    </node>
  </group>
</launch>
