<launch>
  <!-- rviz with the hexa display config, in the vehicle's namespace (the config's topics are
       relative: markers -> /<ns>/markers, odom -> /<ns>/odom). Markers come from the
       hexa_rviz/Markers nodelet (launch/markers.launch, or sim.launch rviz:=true). -->
  <arg name="ns" default="hexa"/>
  <arg name="config" default="$(find hexa_rviz)/config/hexa.rviz"/>
  <node pkg="rviz" type="rviz" name="rviz" ns="$(arg ns)" args="-d $(arg config)"
        required="false" output="log"/>
</launch>
