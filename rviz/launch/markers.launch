<launch>
  <!-- The hexa_rviz/Markers nodelet in namespace ns: loaded into `manager` (a nodelet manager
       in the same namespace, e.g. the vehicle's) or, with manager:="", standalone. -->
  <arg name="ns" default="hexa"/>
  <arg name="manager" default=""/>
  <arg name="vehicle_file"/>
  <arg name="rate" default="30.0"/>
  <arg name="trail_length" default="2000"/>
  <arg name="trail_period" default="0.05"/>
  <arg name="frame_id" default="world"/>
  <arg name="show_labels" default="true"/>
  <arg name="nodelet_args" value="$(eval 'standalone hexa_rviz/Markers' if arg('manager') == '' else 'load hexa_rviz/Markers ' + arg('manager'))"/>
  <node pkg="nodelet" type="nodelet" name="markers" ns="$(arg ns)" args="$(arg nodelet_args)"
        output="screen">
    <param name="vehicle_file" value="$(arg vehicle_file)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="trail_length" value="$(arg trail_length)"/>
    <param name="trail_period" value="$(arg trail_period)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
    <param name="show_labels" value="$(arg show_labels)"/>
  </node>
</launch>
