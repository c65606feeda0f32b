<library path="lib/libhexa_bringup_nodelets">
  <class name="hexa_bringup/Recorder" type="hexa_bringup::Recorder" base_class_type="nodelet::Nodelet">
    <description>Lossless in-manager bag recorder (rosbag C++ API, unbounded queue, writer thread).</description>
  </class>
  <class name="hexa_bringup/BenchPlant" type="hexa_bringup::BenchPlant" base_class_type="nodelet::Nodelet">
    <description>Benchmark only: bare lockstep plant publishing PlantState without physics.</description>
  </class>
  <class name="hexa_bringup/BenchRelay" type="hexa_bringup::BenchRelay" base_class_type="nodelet::Nodelet">
    <description>Benchmark only: trivial stage republishing each input as one message of a chain type.</description>
  </class>
  <class name="hexa_bringup/LatencyProbe" type="hexa_bringup::LatencyProbe" base_class_type="nodelet::Nodelet">
    <description>Benchmark: lockstep steps/s and state to motor_cmd latency, written as JSON.</description>
  </class>
</library>
