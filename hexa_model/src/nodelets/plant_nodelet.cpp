// hexa_model/Plant: ROS wrapper of hexa_model::MultirotorPlant. Converts messages and
// parameters, owns simulated time (/clock) and runs the lockstep protocol of
// docs/ARCHITECTURE.md. All physics lives in the library.
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/UInt64.h>  // scenario_clearance
#include <tf2_ros/transform_broadcaster.h>
#include <boost/make_shared.hpp>
#include <pluginlib/class_list_macros.hpp>

#include <hexa_msgs/MotorCommand.h>
#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/PlantStatus.h>
#include <hexa_msgs/RotorFault.h>
#include <hexa_msgs/RotorSpeeds.h>
#include <hexa_msgs/conversions.h>
#include <hexa_msgs/topics.h>

#include "hexa_model/multirotor_plant.h"
#include "hexa_model/ros/vehicle_param.h"
#include "hexa_model/rotation.h"

namespace hexa_model {

class PlantNodelet : public nodelet::Nodelet {
 public:
  PlantNodelet() = default;

 private:
  enum class MotorInput { kThrottle, kRotorSpeed };
  enum class Verdict { kAccepted, kClamped, kRejected };

  void onInit() override;
  void readParameters(ros::NodeHandle& pnh);

  // Inputs.
  void motorCmdCallback(const hexa_msgs::MotorCommand::ConstPtr& msg);
  void rotorSpeedCallback(const hexa_msgs::RotorSpeeds::ConstPtr& msg);
  void disturbanceCallback(const geometry_msgs::WrenchStamped::ConstPtr& msg);
  void rotorFaultCallback(const hexa_msgs::RotorFault::ConstPtr& msg);
  void clearanceCallback(const std_msgs::UInt64::ConstPtr& msg);
  // Disturbances and faults stamped ahead of sim time wait for the step that starts at their
  // stamp (under mutex_); false (with the reason) when the stamp is too far ahead to keep.
  bool schedule(const ros::Time& stamp, std::function<void()> apply, std::string& reason);
  void applyDueInputs();
  // Common path of both command types (under mutex_).
  void handleCommand(std::uint64_t step, const std::vector<double>& values);
  Verdict checkCommand(const std::vector<double>& values, Eigen::VectorXd& out,
                       std::string& reason) const;

  // Time loop.
  void paceTimerCallback(const ros::WallTimerEvent&);
  void watchdogCallback(const ros::WallTimerEvent&);
  void freeRunCallback(const ros::WallTimerEvent&);
  void statusCallback(const ros::WallTimerEvent&);
  void releaseStep();  // lockstep: step now or when wall time has caught up
  void stepAndPublish();
  void hold();  // wait_for_clearance: the next step is not cleared yet
  void publishState(bool republish);

  std::mutex mutex_;
  std::unique_ptr<MultirotorPlant> plant_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_broadcaster_;

  // Parameters.
  double rate_ = 1000.0;
  double real_time_factor_ = 1.0;
  bool lockstep_ = true;
  double lockstep_timeout_ = 0.5;
  MotorInput motor_input_ = MotorInput::kThrottle;
  int odom_decimation_ = 10;
  bool publish_clock_ = true;
  double status_rate_ = 1.0;
  bool apply_rotor_faults_ = true;
  bool wait_for_clearance_ = false;
  double max_disturbance_force_ = 0.0;
  double max_disturbance_torque_ = 0.0;
  std::string world_frame_;
  std::string body_frame_;

  ros::Publisher state_pub_, odom_pub_, clock_pub_, status_pub_, hold_pub_;
  ros::Subscriber cmd_sub_, disturbance_sub_, fault_sub_, clearance_sub_;
  ros::WallTimer pace_timer_, watchdog_timer_, free_run_timer_, status_timer_;

  // Lockstep bookkeeping (all under mutex_).
  bool awaiting_command_ = false;  // state k published, its answer not yet used
  bool step_pending_ = false;      // answer of k used, k+1 not yet published (pacing)
  bool published_once_ = false;
  ros::WallTime last_publish_wall_;
  ros::WallTime pace_ref_wall_;  // wall time at which state pace_ref_step_ was due
  std::uint64_t pace_ref_step_ = 0;
  hexa_msgs::PlantState::ConstPtr last_state_msg_;
  // Free-running: step of the last command applied (zero-order hold).
  std::uint64_t last_command_step_ = std::numeric_limits<std::uint64_t>::max();
  bool have_command_ = false;
  // Scenario lockstep (~wait_for_clearance): the plant publishes states up to step clearance_.
  std::uint64_t clearance_ = 0;
  bool held_ = false;
  ros::WallTime held_since_;

  struct TimedInput {
    double stamp;  // s sim; applied before the step that starts at or after it
    std::function<void()> apply;
  };
  std::deque<TimedInput> pending_inputs_;  // arrival order

  // Counters reported in plant_status.
  hexa_msgs::PlantStatus counters_;
  double status_last_sim_ = 0.0;
  ros::WallTime status_last_wall_;
};

void PlantNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  VehicleParams params;
  try {
    params = loadVehicleParam(pnh);
  } catch (const std::exception& e) {
    NODELET_FATAL("%s", e.what());
    throw;
  }
  readParameters(pnh);

  PlantOptions options;
  options.dt = 1.0 / rate_;
  pnh.param("ideal_motors", options.ideal_motors, false);
  pnh.param("ground_contact", options.ground_contact, true);
  pnh.param("rotor_acceleration_torque", options.rotor_acceleration_torque, true);
  pnh.param("drag", options.drag, true);
  plant_ = std::make_unique<MultirotorPlant>(params, options);

  std::vector<double> initial_position{0.0, 0.0, 0.0};
  pnh.param("initial_position", initial_position, initial_position);
  double initial_yaw = 0.0;
  pnh.param("initial_yaw", initial_yaw, 0.0);
  if (initial_position.size() != 3 || !hexa_msgs::allFinite(initial_position) ||
      !std::isfinite(initial_yaw)) {
    NODELET_FATAL(
        "~initial_position must be 3 finite numbers [x, y, z] (m) and ~initial_yaw finite (rad)");
    throw std::invalid_argument("hexa_model/Plant: bad ~initial_position or ~initial_yaw");
  }
  PlantState initial;
  initial.position = Eigen::Vector3d(initial_position[0], initial_position[1], initial_position[2]);
  initial.orientation = quaternionFromEulerZYX({0.0, 0.0, initial_yaw});
  // A vehicle that starts in the air starts in hover trim (rotors at the hover speed, as the
  // library-level closed-loop tests do), not with stopped rotors dropping it; on the ground the
  // rotors start at rest.
  if (initial.position.z() > 0.0) {
    initial.rotor_speeds = Eigen::VectorXd::Constant(params.numRotors(), hoverRotorSpeed(params));
  }
  plant_->reset(initial);

  const double arm = [&] {
    double a = 0.0;
    for (const auto& r : params.rotors) a = std::max(a, r.arm);
    return a;
  }();
  pnh.param("max_disturbance_force", max_disturbance_force_, 10.0 * params.mass * params.gravity);
  pnh.param("max_disturbance_torque", max_disturbance_torque_,
            10.0 * params.mass * params.gravity * arm);

  counters_.target_real_time_factor = real_time_factor_;
  counters_.lockstep = lockstep_;
  counters_.wait_for_clearance = wait_for_clearance_;

  state_pub_ = nh.advertise<hexa_msgs::PlantState>(hexa_msgs::topics::kState, 100);
  odom_pub_ = nh.advertise<nav_msgs::Odometry>(hexa_msgs::topics::kOdom, 10);
  status_pub_ = nh.advertise<hexa_msgs::PlantStatus>(hexa_msgs::topics::kPlantStatus, 10);
  // /clock is the process-wide ROS time source, advertised on a handle without this nodelet's
  // remappings: vehicle.launch remaps /clock away from the loader processes (which would each
  // receive every step over TCP for nothing), and the loader's remappings reach this nodelet.
  if (publish_clock_) clock_pub_ = ros::NodeHandle().advertise<rosgraph_msgs::Clock>("/clock", 100);
  tf_broadcaster_ = std::make_unique<tf2_ros::TransformBroadcaster>();

  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  if (motor_input_ == MotorInput::kThrottle) {
    cmd_sub_ = nh.subscribe(hexa_msgs::topics::kMotorCmd, 10, &PlantNodelet::motorCmdCallback, this,
                            hints);
  } else {
    cmd_sub_ = nh.subscribe(hexa_msgs::topics::kRotorSpeedCmd, 10,
                            &PlantNodelet::rotorSpeedCallback, this, hints);
  }
  // Scenario events arrive while the plant holds for the player: no Nagle delay on them either.
  disturbance_sub_ = nh.subscribe(hexa_msgs::topics::kDisturbance, 10,
                                  &PlantNodelet::disturbanceCallback, this, hints);
  if (apply_rotor_faults_) {
    fault_sub_ = nh.subscribe(hexa_msgs::topics::kRotorFault, 10, &PlantNodelet::rotorFaultCallback,
                              this, hints);
  }
  if (wait_for_clearance_) {
    // The held state, latched: a player that connects late still gets where the plant holds and
    // the state it starts from (low rate: once per scenario event).
    hold_pub_ =
        nh.advertise<hexa_msgs::PlantState>(hexa_msgs::topics::kScenarioHold, 1, /*latch=*/true);
    clearance_sub_ = nh.subscribe(hexa_msgs::topics::kScenarioClearance, 10,
                                  &PlantNodelet::clearanceCallback, this, hints);
  }

  // No publishing here (onInit never blocks and nobody is connected yet): the watchdog
  // publishes state 0 on its first tick and republishes it until the loop starts.
  status_last_wall_ = ros::WallTime::now();
  if (lockstep_) {
    pace_timer_ = nh.createWallTimer(ros::WallDuration(1.0), &PlantNodelet::paceTimerCallback, this,
                                     /*oneshot=*/true, /*autostart=*/false);
    watchdog_timer_ =
        nh.createWallTimer(ros::WallDuration(std::max(0.005, lockstep_timeout_ / 4.0)),
                           &PlantNodelet::watchdogCallback, this);
  } else {
    free_run_timer_ = nh.createWallTimer(ros::WallDuration(1.0 / (rate_ * real_time_factor_)),
                                         &PlantNodelet::freeRunCallback, this);
  }
  status_timer_ = nh.createWallTimer(ros::WallDuration(1.0 / status_rate_),
                                     &PlantNodelet::statusCallback, this);

  NODELET_INFO("plant '%s': %d rotors, %.0f Hz, real_time_factor %.2f, %s%s, motor input %s%s",
               params.name.c_str(), params.numRotors(), rate_, real_time_factor_,
               lockstep_ ? "lockstep" : "free-running",
               wait_for_clearance_ ? " (steps as far as the scenario player's clearance)" : "",
               motor_input_ == MotorInput::kThrottle ? "throttle (motor_cmd)"
                                                     : "rotor speed (rotor_speed_cmd)",
               options.ideal_motors ? ", ideal motors" : "");
}

void PlantNodelet::readParameters(ros::NodeHandle& pnh) {
  auto fail = [this](const std::string& why) {
    NODELET_FATAL("%s", why.c_str());
    throw std::invalid_argument("hexa_model/Plant: " + why);
  };
  pnh.param("rate", rate_, 1000.0);
  if (!std::isfinite(rate_) || rate_ <= 0.0 || rate_ > 1e6) fail("~rate must be in (0, 1e6] Hz");
  pnh.param("real_time_factor", real_time_factor_, 1.0);
  if (!std::isfinite(real_time_factor_) || real_time_factor_ < 0.0)
    fail("~real_time_factor must be >= 0");
  pnh.param("lockstep", lockstep_, true);
  if (!lockstep_ && real_time_factor_ <= 0.0) {
    fail(
        "free-running mode (~lockstep false) needs ~real_time_factor > 0 (it steps on a wall "
        "clock)");
  }
  pnh.param("wait_for_clearance", wait_for_clearance_, false);
  if (wait_for_clearance_ && !lockstep_) {
    fail("~wait_for_clearance needs ~lockstep true (a free-running plant steps on the wall clock)");
  }
  pnh.param("lockstep_timeout", lockstep_timeout_, 0.5);
  if (!std::isfinite(lockstep_timeout_) || lockstep_timeout_ <= 0.0)
    fail("~lockstep_timeout must be > 0 s");
  std::string motor_input;
  pnh.param<std::string>("motor_input", motor_input, "throttle");
  if (motor_input == "throttle") {
    motor_input_ = MotorInput::kThrottle;
  } else if (motor_input == "rotor_speed") {
    motor_input_ = MotorInput::kRotorSpeed;
  } else {
    fail("~motor_input must be 'throttle' or 'rotor_speed', not '" + motor_input + "'");
  }
  pnh.param("odom_decimation", odom_decimation_, 10);
  if (odom_decimation_ < 1) fail("~odom_decimation must be >= 1");
  pnh.param("publish_clock", publish_clock_, true);
  pnh.param("status_rate", status_rate_, 1.0);
  if (!std::isfinite(status_rate_) || status_rate_ <= 0.0) fail("~status_rate must be > 0 Hz");
  pnh.param("apply_rotor_faults", apply_rotor_faults_, true);
  std::string tf_prefix;
  pnh.param<std::string>("tf_prefix", tf_prefix, "");
  world_frame_ = hexa_msgs::topics::kWorldFrame;
  body_frame_ = tf_prefix + hexa_msgs::topics::kBodyFrame;
}

PlantNodelet::Verdict PlantNodelet::checkCommand(const std::vector<double>& values,
                                                 Eigen::VectorXd& out, std::string& reason) const {
  const int n = plant_->params().numRotors();
  if (static_cast<int>(values.size()) != n) {
    reason = "has " + std::to_string(values.size()) + " entries, the vehicle has " +
             std::to_string(n) + " rotors";
    return Verdict::kRejected;
  }
  if (!hexa_msgs::allFinite(values)) {
    reason = "contains NaN or Inf";
    return Verdict::kRejected;
  }
  out = hexa_msgs::toEigen(values);
  double lo = 0.0, hi = 1.0;  // throttle
  if (motor_input_ == MotorInput::kRotorSpeed) {
    const MotorParams& m = plant_->params().motor;
    lo = 0.0;
    hi = m.bias + m.gain;  // fastest speed a throttle of 1 reaches
  }
  if (out.minCoeff() < lo || out.maxCoeff() > hi) {
    reason = "has entries outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    out = out.cwiseMax(lo).cwiseMin(hi);
    return Verdict::kClamped;
  }
  return Verdict::kAccepted;
}

void PlantNodelet::motorCmdCallback(const hexa_msgs::MotorCommand::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  handleCommand(msg->step, msg->throttle);
}

void PlantNodelet::rotorSpeedCallback(const hexa_msgs::RotorSpeeds::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  handleCommand(msg->step, msg->speeds);
}

void PlantNodelet::handleCommand(std::uint64_t step, const std::vector<double>& values) {
  const char* topic = motor_input_ == MotorInput::kThrottle ? "motor_cmd" : "rotor_speed_cmd";
  const std::uint64_t current = plant_->state().step;
  if (lockstep_) {
    // Only the answer to the state we are waiting for counts; anything else is dropped.
    if (!awaiting_command_ || step != current) {
      ++counters_.commands_stale;
      NODELET_WARN_THROTTLE(
          1.0, "%s for step %lu dropped: waiting for step %lu%s (%lu dropped so far)", topic,
          static_cast<unsigned long>(step), static_cast<unsigned long>(current),
          awaiting_command_ ? "" : " to be published",
          static_cast<unsigned long>(counters_.commands_stale));
      return;
    }
  } else if (have_command_ && step < last_command_step_) {
    ++counters_.commands_stale;
    NODELET_WARN_THROTTLE(1.0, "%s for step %lu dropped: out of order (last used %lu)", topic,
                          static_cast<unsigned long>(step),
                          static_cast<unsigned long>(last_command_step_));
    return;
  }

  Eigen::VectorXd command;
  std::string reason;
  const Verdict verdict = checkCommand(values, command, reason);
  if (verdict == Verdict::kRejected) {
    ++counters_.commands_rejected;
    NODELET_WARN_THROTTLE(
        1.0, "%s for step %lu rejected (%s): holding the previous command (%lu rejected so far)",
        topic, static_cast<unsigned long>(step), reason.c_str(),
        static_cast<unsigned long>(counters_.commands_rejected));
  } else {
    if (verdict == Verdict::kClamped) {
      ++counters_.commands_clamped;
      NODELET_WARN_THROTTLE(1.0, "%s for step %lu %s: clamped (%lu clamped so far)", topic,
                            static_cast<unsigned long>(step), reason.c_str(),
                            static_cast<unsigned long>(counters_.commands_clamped));
    }
    ++counters_.commands_accepted;
    if (motor_input_ == MotorInput::kThrottle) {
      plant_->setThrottle(command);
    } else {
      plant_->setRotorSpeedCommand(command);
    }
  }

  if (lockstep_) {
    // A refused answer still releases the step, with the previous command held: the stage
    // that sent it will not answer state k again, so waiting would only stall the loop.
    awaiting_command_ = false;
    releaseStep();
  } else if (verdict != Verdict::kRejected) {
    last_command_step_ = step;
    have_command_ = true;
  }
}

void PlantNodelet::releaseStep() {
  if (real_time_factor_ <= 0.0) {
    stepAndPublish();
    return;
  }
  const double wall_dt = plant_->options().dt / real_time_factor_;
  const std::uint64_t next = plant_->state().step + 1;
  ros::WallTime due =
      pace_ref_wall_ + ros::WallDuration(static_cast<double>(next - pace_ref_step_) * wall_dt);
  const ros::WallTime now = ros::WallTime::now();
  if (now >= due) {
    // Behind schedule (slow graph, or a pause): restart the schedule instead of bursting.
    if ((now - due).toSec() > std::max(0.05, 5.0 * wall_dt)) {
      pace_ref_wall_ = now;
      pace_ref_step_ = next;
    }
    stepAndPublish();
    return;
  }
  step_pending_ = true;
  pace_timer_.stop();
  pace_timer_.setPeriod(due - now);
  pace_timer_.start();
}

void PlantNodelet::paceTimerCallback(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!step_pending_) return;
  step_pending_ = false;
  stepAndPublish();
}

void PlantNodelet::stepAndPublish() {
  if (wait_for_clearance_ && plant_->state().step >= clearance_) {
    hold();
    return;
  }
  held_ = false;
  applyDueInputs();
  plant_->step();
  publishState(false);
}

void PlantNodelet::hold() {
  // Entered once per held step: while held no state is out, so no command can step us here again.
  held_ = true;
  held_since_ = ros::WallTime::now();
  hold_pub_.publish(last_state_msg_);  // the state just answered (lockstep published it)
}

void PlantNodelet::clearanceCallback(const std_msgs::UInt64::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Taken as sent, also backwards: a player that restarts clears from where the plant is.
  clearance_ = msg->data;
  if (held_ && plant_->state().step < clearance_) releaseStep();
}

bool PlantNodelet::schedule(const ros::Time& stamp, std::function<void()> apply,
                            std::string& reason) {
  // Stamps up to an hour ahead are kept (a scenario sends an event one step early); a stamp
  // further out is a unit error, and a long queue a flood that would hold memory for nothing.
  constexpr double kMaxLead = 3600.0;  // s sim
  constexpr std::size_t kMaxPending = 1000;
  const double now = plant_->state().time;
  const double t = stamp.toSec();
  if (t <= now) {
    apply();  // stamp 0 (rostopic pub) or past: from the next step
    return true;
  }
  if (t - now > kMaxLead) {
    reason = "stamped " + std::to_string(t - now) + " s ahead of sim time (at most 3600 s)";
    return false;
  }
  if (pending_inputs_.size() >= kMaxPending) {
    reason = "1000 inputs already wait for their stamp";
    return false;
  }
  pending_inputs_.push_back({t, std::move(apply)});
  return true;
}

void PlantNodelet::applyDueInputs() {
  // Sim times are sums of floats: an input stamped within 1 ns of the step is due at it.
  const double now = plant_->state().time + 1e-9;
  for (auto it = pending_inputs_.begin(); it != pending_inputs_.end();) {
    if (it->stamp <= now) {
      it->apply();
      it = pending_inputs_.erase(it);
    } else {
      ++it;
    }
  }
}

void PlantNodelet::publishState(bool republish) {
  const ros::WallTime now = ros::WallTime::now();
  if (lockstep_) awaiting_command_ = true;
  last_publish_wall_ = now;
  if (!published_once_) {
    published_once_ = true;
    pace_ref_wall_ = now;
    pace_ref_step_ = plant_->state().step;
  }
  if (republish && last_state_msg_) {
    // Same step, same stamp: the lockstep stages drop it if they have answered it already.
    state_pub_.publish(last_state_msg_);
    return;
  }
  const PlantState& s = plant_->state();
  const ros::Time stamp(s.time);
  if (!s.position.allFinite() || !s.velocity.allFinite() || !s.angular_velocity.allFinite()) {
    // Cannot happen with validated inputs; never publish it if it does.
    NODELET_ERROR_THROTTLE(1.0, "plant state at step %lu is not finite: not published",
                           static_cast<unsigned long>(s.step));
    return;
  }

  auto msg = boost::make_shared<hexa_msgs::PlantState>();
  msg->header.stamp = stamp;
  msg->header.frame_id = world_frame_;
  msg->step = s.step;
  msg->position = hexa_msgs::toPointMsg(s.position);
  msg->velocity = hexa_msgs::toVector3Msg(s.velocity);
  msg->velocity_body = hexa_msgs::toVector3Msg(s.velocityBody());
  msg->acceleration = hexa_msgs::toVector3Msg(plant_->accelerationWorld());
  msg->orientation = hexa_msgs::toQuaternionMsg(s.orientation);
  msg->euler = hexa_msgs::toVector3Msg(s.eulerZYX());
  msg->angular_velocity = hexa_msgs::toVector3Msg(s.angular_velocity);
  msg->rotor_speeds = hexa_msgs::toStdVector(s.rotor_speeds);
  if (motor_input_ == MotorInput::kThrottle)
    msg->throttle = hexa_msgs::toStdVector(plant_->throttle());
  msg->on_ground = s.on_ground;
  last_state_msg_ = msg;
  state_pub_.publish(msg);

  if (publish_clock_) {
    auto clock = boost::make_shared<rosgraph_msgs::Clock>();
    clock->clock = stamp;
    clock_pub_.publish(clock);
  }

  if (s.step % static_cast<std::uint64_t>(odom_decimation_) == 0) {
    auto odom = boost::make_shared<nav_msgs::Odometry>();
    odom->header.stamp = stamp;
    odom->header.frame_id = world_frame_;
    odom->child_frame_id = body_frame_;
    odom->pose.pose.position = msg->position;
    odom->pose.pose.orientation = msg->orientation;
    // nav_msgs/Odometry: twist in the child (body) frame.
    odom->twist.twist.linear = msg->velocity_body;
    odom->twist.twist.angular = msg->angular_velocity;
    odom_pub_.publish(odom);

    geometry_msgs::TransformStamped tf;
    tf.header = odom->header;
    tf.child_frame_id = body_frame_;
    tf.transform.translation.x = s.position.x();
    tf.transform.translation.y = s.position.y();
    tf.transform.translation.z = s.position.z();
    tf.transform.rotation = msg->orientation;
    tf_broadcaster_->sendTransform(tf);
  }
}

void PlantNodelet::watchdogCallback(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!published_once_) {
    publishState(false);  // state 0
    return;
  }
  if (!awaiting_command_) {
    // Held for the scenario player (not republished: the player gets the held state from
    // scenario_hold). Only a long hold is worth a word: the player takes a second to start.
    if (held_ && (ros::WallTime::now() - held_since_).toSec() > 5.0) {
      NODELET_WARN_THROTTLE(
          10.0, "holding at step %lu for %.0f s: waiting for the scenario player's clearance on %s",
          static_cast<unsigned long>(plant_->state().step),
          (ros::WallTime::now() - held_since_).toSec(), clearance_sub_.getTopic().c_str());
    }
    return;
  }
  if ((ros::WallTime::now() - last_publish_wall_).toSec() < lockstep_timeout_) return;
  ++counters_.lockstep_timeouts;
  NODELET_WARN_THROTTLE(
      5.0, "no %s for step %lu within %.2f s: republishing the state (%lu times so far)",
      motor_input_ == MotorInput::kThrottle ? "motor_cmd" : "rotor_speed_cmd",
      static_cast<unsigned long>(plant_->state().step), lockstep_timeout_,
      static_cast<unsigned long>(counters_.lockstep_timeouts));
  // The pacing schedule restarts from here, so the wait does not turn into a burst.
  pace_ref_wall_ = ros::WallTime::now();
  pace_ref_step_ = plant_->state().step;
  publishState(true);
}

void PlantNodelet::freeRunCallback(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  const ros::WallTime now = ros::WallTime::now();
  if (!published_once_) {
    publishState(false);  // state 0; the schedule starts here
    return;
  }
  // Sim time follows wall time * real_time_factor: take every step that is due (a late timer
  // tick is caught up), but never more than kMaxCatchUp per tick; beyond that the schedule
  // restarts (the plant runs slower than requested, visible in plant_status).
  constexpr std::uint64_t kMaxCatchUp = 20;
  const double wall_dt = plant_->options().dt / real_time_factor_;
  const std::uint64_t due_step =
      pace_ref_step_ + static_cast<std::uint64_t>((now - pace_ref_wall_).toSec() / wall_dt);
  std::uint64_t steps = due_step > plant_->state().step ? due_step - plant_->state().step : 0;
  if (steps > kMaxCatchUp) {
    steps = kMaxCatchUp;
    pace_ref_wall_ = now;
    pace_ref_step_ = plant_->state().step + steps;
  }
  for (std::uint64_t i = 0; i < steps; ++i) {
    if (!have_command_ || last_command_step_ != plant_->state().step) {
      // The answer to the state just published has not arrived: hold the last command.
      ++counters_.deadlines_missed;
    }
    stepAndPublish();
  }
}

void PlantNodelet::disturbanceCallback(const geometry_msgs::WrenchStamped::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string& frame = msg->header.frame_id;
  std::string reason;
  const Eigen::Vector3d force = hexa_msgs::toEigen(msg->wrench.force);
  const Eigen::Vector3d torque = hexa_msgs::toEigen(msg->wrench.torque);
  if (!frame.empty() && frame != body_frame_ && frame != hexa_msgs::topics::kBodyFrame) {
    reason = "frame '" + frame + "' is not the body frame '" + body_frame_ + "'";
  } else if (!force.allFinite() || !torque.allFinite()) {
    reason = "contains NaN or Inf";
  } else if (force.norm() > max_disturbance_force_ || torque.norm() > max_disturbance_torque_) {
    reason = "exceeds ~max_disturbance_force " + std::to_string(max_disturbance_force_) +
             " N or ~max_disturbance_torque " + std::to_string(max_disturbance_torque_) + " N m";
  }
  if (reason.empty() &&
      schedule(
          msg->header.stamp, [this, force, torque] { plant_->setExternalWrench(force, torque); },
          reason)) {
    return;
  }
  ++counters_.disturbances_rejected;
  NODELET_WARN_THROTTLE(
      1.0, "disturbance rejected (%s); the previous one stays applied (%lu rejected so far)",
      reason.c_str(), static_cast<unsigned long>(counters_.disturbances_rejected));
}

void PlantNodelet::rotorFaultCallback(const hexa_msgs::RotorFault::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  const int n = plant_->params().numRotors();
  if (msg->rotor < 1 || msg->rotor > n || !std::isfinite(msg->efficiency) ||
      msg->efficiency < 0.0 || msg->efficiency > 1.0) {
    ++counters_.faults_rejected;
    NODELET_WARN_THROTTLE(
        1.0, "rotor_fault rejected: rotor %d must be in 1..%d and efficiency %g in [0, 1]",
        static_cast<int>(msg->rotor), n, msg->efficiency);
    return;
  }
  const int rotor = msg->rotor;
  const double efficiency = msg->efficiency;
  std::string reason;
  const bool kept = schedule(
      msg->header.stamp,
      [this, rotor, efficiency] {
        plant_->setRotorEfficiency(rotor - 1, efficiency);
        NODELET_INFO("rotor %d efficiency set to %.3f in the plant from t = %.4f s", rotor,
                     efficiency, plant_->state().time);
      },
      reason);
  if (!kept) {
    ++counters_.faults_rejected;
    NODELET_WARN_THROTTLE(1.0, "rotor_fault rejected (%s)", reason.c_str());
  }
}

void PlantNodelet::statusCallback(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  const ros::WallTime now = ros::WallTime::now();
  const double sim = plant_->state().time;
  const double wall = (now - status_last_wall_).toSec();
  auto msg = boost::make_shared<hexa_msgs::PlantStatus>(counters_);
  msg->header.stamp = ros::Time(sim);
  msg->step = plant_->state().step;
  msg->sim_time = sim;
  msg->real_time_factor = wall > 0.0 ? (sim - status_last_sim_) / wall : 0.0;
  msg->inputs_pending = pending_inputs_.size();
  msg->clearance = clearance_;
  msg->held = held_;
  status_last_sim_ = sim;
  status_last_wall_ = now;
  status_pub_.publish(msg);
}

}  // namespace hexa_model

PLUGINLIB_EXPORT_CLASS(hexa_model::PlantNodelet, nodelet::Nodelet)
