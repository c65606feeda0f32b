// hexa_bringup/BenchRelay (scripts/benchmark_graph; not part of a simulation): one trivial
// stage: on each input message it publishes one output message of a configured hexa_msgs type
// with the same step and stamp, carrying the input's state on as the real stages do (the state
// itself, or the one a streamed input carries). A chain state -> rate_setpoint -> torque_thrust
// -> rotor_speed_cmd -> motor_cmd has the hops, message types and sizes of the real chain.
#include <functional>
#include <string>

#include <hexa_msgs/MotorCommand.h>
#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/RateSetpoint.h>
#include <hexa_msgs/RotorSpeeds.h>
#include <hexa_msgs/TorqueThrust.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <pluginlib/class_list_macros.hpp>

#include "bench_messages.h"

namespace hexa_bringup {
using bench::size;

// The state a message carries on the lockstep path (none for a motor command).
inline const hexa_msgs::PlantState* carried(const hexa_msgs::PlantState& m) { return &m; }
inline const hexa_msgs::PlantState* carried(const hexa_msgs::RateSetpoint& m) { return &m.state; }
inline const hexa_msgs::PlantState* carried(const hexa_msgs::TorqueThrust& m) { return &m.state; }
inline const hexa_msgs::PlantState* carried(const hexa_msgs::RotorSpeeds& m) { return &m.state; }
inline const hexa_msgs::PlantState* carried(const hexa_msgs::MotorCommand&) { return nullptr; }

template <class Out>
void carry(Out& out, const hexa_msgs::PlantState* state) {
  if (state) out.state = *state;
}
inline void carry(hexa_msgs::PlantState&, const hexa_msgs::PlantState*) {}
inline void carry(hexa_msgs::MotorCommand&, const hexa_msgs::PlantState*) {}

class BenchRelay : public nodelet::Nodelet {
 private:
  using Forward =
      std::function<void(std::uint64_t, const std_msgs::Header&, const hexa_msgs::PlantState*)>;

  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    rotors_ = pnh.param("rotors", 6);
    std::string input, input_type, output, output_type;
    if (!pnh.getParam("input", input) || !pnh.getParam("output", output)) {
      NODELET_FATAL("~input and ~output (topic names) are required");
      throw std::runtime_error("hexa_bringup/BenchRelay: ~input and ~output are required");
    }
    input_type = pnh.param<std::string>("input_type", input);
    output_type = pnh.param<std::string>("output_type", output);
    if (!advertise(output_type, output) || !subscribe(input_type, input)) {
      NODELET_FATAL(
          "types must be one of state, rate_setpoint, torque_thrust, rotor_speed_cmd, "
          "motor_cmd (input '%s', output '%s')",
          input_type.c_str(), output_type.c_str());
      throw std::runtime_error("hexa_bringup/BenchRelay: unknown message type");
    }
  }

  template <class Out>
  void advertiseAs(const std::string& topic) {
    pub_ = getNodeHandle().advertise<Out>(topic, 10);
    forward_ = [this](std::uint64_t step, const std_msgs::Header& header,
                      const hexa_msgs::PlantState* state) {
      auto m = boost::make_shared<Out>();
      size(*m, rotors_);
      m->header = header;
      m->step = step;
      carry(*m, state);
      pub_.publish(m);
    };
  }
  bool advertise(const std::string& type, const std::string& topic) {
    if (type == "state")
      advertiseAs<hexa_msgs::PlantState>(topic);
    else if (type == "rate_setpoint")
      advertiseAs<hexa_msgs::RateSetpoint>(topic);
    else if (type == "torque_thrust")
      advertiseAs<hexa_msgs::TorqueThrust>(topic);
    else if (type == "rotor_speed_cmd")
      advertiseAs<hexa_msgs::RotorSpeeds>(topic);
    else if (type == "motor_cmd")
      advertiseAs<hexa_msgs::MotorCommand>(topic);
    else
      return false;
    return true;
  }

  template <class In>
  void subscribeAs(const std::string& topic) {
    // Unbounded queue: a relay off the lockstep path (e.g. the test's `bench_echo`) falls behind
    // a free-running loop by more than a few messages and would otherwise drop.
    sub_ = getNodeHandle().subscribe<In>(topic, 0,
                                         boost::function<void(const boost::shared_ptr<In const>&)>(
                                             [this](const boost::shared_ptr<In const>& m) {
                                               forward_(m->step, m->header, carried(*m));
                                             }),
                                         ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  }
  bool subscribe(const std::string& type, const std::string& topic) {
    if (type == "state")
      subscribeAs<hexa_msgs::PlantState>(topic);
    else if (type == "rate_setpoint")
      subscribeAs<hexa_msgs::RateSetpoint>(topic);
    else if (type == "torque_thrust")
      subscribeAs<hexa_msgs::TorqueThrust>(topic);
    else if (type == "rotor_speed_cmd")
      subscribeAs<hexa_msgs::RotorSpeeds>(topic);
    else if (type == "motor_cmd")
      subscribeAs<hexa_msgs::MotorCommand>(topic);
    else
      return false;
    return true;
  }

  int rotors_ = 6;
  ros::Publisher pub_;
  ros::Subscriber sub_;
  Forward forward_;
};
}  // namespace hexa_bringup

PLUGINLIB_EXPORT_CLASS(hexa_bringup::BenchRelay, nodelet::Nodelet)
