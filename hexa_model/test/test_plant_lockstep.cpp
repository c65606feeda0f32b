// rostest: lockstep determinism. Two plant instances (one in a nodelet manager at
// real_time_factor 0, one in its own process paced at 1.0) are fed the same command sequence
// by this node; their states must be bit-identical, and identical to the library driven
// directly with the same commands.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <boost/make_shared.hpp>

#include <hexa_msgs/MotorCommand.h>
#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/conversions.h>

#include "hexa_model/multirotor_plant.h"
#include "hexa_model/rotation.h"
#include "hexa_model/vehicle_params_io.h"

namespace {

constexpr std::uint64_t kSteps = 1500;

// The command answering state k: a function of k only, climbing and rolling the vehicle.
std::vector<double> commandFor(std::uint64_t k, int n) {
  std::vector<double> throttle(n);
  for (int i = 0; i < n; ++i)
    throttle[i] = 0.66 + 0.03 * std::sin(0.013 * static_cast<double>(k) + 1.1 * i);
  return throttle;
}

class Driver {
 public:
  Driver(ros::NodeHandle& nh, const std::string& ns) {
    pub_ = nh.advertise<hexa_msgs::MotorCommand>(ns + "/motor_cmd", 10);
    sub_ = nh.subscribe(ns + "/state", 100, &Driver::callback, this,
                        ros::TransportHints().tcpNoDelay());
  }
  bool done() const { return states_.size() > kSteps; }
  const std::map<std::uint64_t, hexa_msgs::PlantState::ConstPtr>& states() const { return states_; }
  int republished() const { return republished_; }

 private:
  void callback(const hexa_msgs::PlantState::ConstPtr& s) {
    auto known = states_.find(s->step);
    if (known != states_.end()) {
      // Republished after a lockstep timeout: our answer was lost (sent before the plant had
      // connected to our publisher). Same content expected; answer again.
      ++republished_;
      EXPECT_EQ(known->second->position.z, s->position.z);
    }
    states_[s->step] = s;
    if (s->step >= kSteps) return;
    auto cmd = boost::make_shared<hexa_msgs::MotorCommand>();
    cmd->header.stamp = s->header.stamp;
    cmd->step = s->step;
    cmd->throttle = commandFor(s->step, static_cast<int>(s->rotor_speeds.size()));
    pub_.publish(cmd);
  }

  ros::Publisher pub_;
  ros::Subscriber sub_;
  std::map<std::uint64_t, hexa_msgs::PlantState::ConstPtr> states_;
  int republished_ = 0;
};

void expectSame(const geometry_msgs::Vector3& a, const geometry_msgs::Vector3& b, const char* what,
                std::uint64_t k) {
  EXPECT_TRUE(a.x == b.x && a.y == b.y && a.z == b.z) << what << " differs at step " << k;
}

// Bit-identical (==, no tolerance) comparison of every numeric field.
void expectIdentical(const hexa_msgs::PlantState& a, const hexa_msgs::PlantState& b) {
  const std::uint64_t k = a.step;
  EXPECT_EQ(a.header.stamp, b.header.stamp) << k;
  EXPECT_TRUE(a.position.x == b.position.x && a.position.y == b.position.y &&
              a.position.z == b.position.z)
      << "position differs at step " << k;
  expectSame(a.velocity, b.velocity, "velocity", k);
  expectSame(a.velocity_body, b.velocity_body, "velocity_body", k);
  expectSame(a.acceleration, b.acceleration, "acceleration", k);
  expectSame(a.euler, b.euler, "euler", k);
  expectSame(a.angular_velocity, b.angular_velocity, "angular_velocity", k);
  EXPECT_TRUE(a.orientation.w == b.orientation.w && a.orientation.x == b.orientation.x &&
              a.orientation.y == b.orientation.y && a.orientation.z == b.orientation.z)
      << "orientation differs at step " << k;
  EXPECT_EQ(a.rotor_speeds, b.rotor_speeds) << k;
  EXPECT_EQ(a.throttle, b.throttle) << k;
  EXPECT_EQ(a.on_ground, b.on_ground) << k;
}

}  // namespace

TEST(PlantLockstep, SameCommandsGiveBitIdenticalStatesAtEveryPace) {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  Driver fast(nh, "fast");    // manager, real_time_factor 0
  Driver paced(nh, "paced");  // own process, real_time_factor 1.0
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (ros::ok() && !(fast.done() && paced.done()) && ros::WallTime::now() < deadline) {
    ros::spinOnce();
    ros::WallDuration(0.0001).sleep();
  }
  ASSERT_TRUE(fast.done()) << "fast plant reached " << fast.states().size() << " states";
  ASSERT_TRUE(paced.done()) << "paced plant reached " << paced.states().size() << " states";

  // Contiguous steps 0..kSteps in both.
  ASSERT_EQ(fast.states().begin()->first, 0u);
  ASSERT_EQ(fast.states().rbegin()->first, kSteps);
  ASSERT_EQ(paced.states().rbegin()->first, kSteps);

  for (std::uint64_t k = 0; k <= kSteps; ++k)
    expectIdentical(*fast.states().at(k), *paced.states().at(k));

  // The same commands through the library directly give the same states (the nodelet only
  // copies doubles).
  std::string vehicle_file;
  ASSERT_TRUE(pnh.getParam("vehicle_file", vehicle_file));
  const hexa_model::VehicleParams params = hexa_model::loadVehicleParams(vehicle_file);
  hexa_model::PlantOptions options;
  options.dt = 0.001;
  hexa_model::MultirotorPlant plant(params, options);
  hexa_model::PlantState initial;
  initial.position = Eigen::Vector3d(1.0, 2.0, 0.0);
  initial.orientation = hexa_model::quaternionFromEulerZYX({0.0, 0.0, 0.5});
  plant.reset(initial);
  for (std::uint64_t k = 0; k < kSteps; ++k) {
    plant.setThrottle(hexa_msgs::toEigen(commandFor(k, params.numRotors())));
    plant.step();
    const hexa_msgs::PlantState& m = *fast.states().at(k + 1);
    const hexa_model::PlantState& s = plant.state();
    ASSERT_TRUE(m.position.x == s.position.x() && m.position.y == s.position.y() &&
                m.position.z == s.position.z())
        << "library and nodelet differ at step " << k + 1;
    ASSERT_TRUE(m.angular_velocity.x == s.angular_velocity.x() &&
                m.angular_velocity.y == s.angular_velocity.y() &&
                m.angular_velocity.z == s.angular_velocity.z());
    ASSERT_TRUE(m.orientation.w == s.orientation.w() && m.orientation.z == s.orientation.z());
    ASSERT_EQ(m.header.stamp, ros::Time(s.time));
  }

  // The comparison is not trivial: the vehicle took off and turned.
  const hexa_msgs::PlantState& last = *fast.states().at(kSteps);
  EXPECT_FALSE(last.on_ground);
  EXPECT_GT(last.position.z, 0.1);
  EXPECT_GT(std::abs(last.angular_velocity.x) + std::abs(last.angular_velocity.y) +
                std::abs(last.angular_velocity.z),
            1e-3);
  RecordProperty("republished_states_fast", fast.republished());
  RecordProperty("republished_states_paced", paced.republished());
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_plant_lockstep");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
