// rostest: hexa_rviz/Markers loaded in a manager (markers_nodelet.test), fed by this test.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include "hexa_msgs/AllocationStatus.h"
#include "hexa_msgs/AttitudeSetpoint.h"
#include "hexa_msgs/PlantState.h"

namespace {

using visualization_msgs::Marker;
using visualization_msgs::MarkerArray;

class MarkersNodeletTest : public ::testing::Test {
 protected:
  void SetUp() override {
    state_pub_ = nh_.advertise<hexa_msgs::PlantState>("state", 100);
    status_pub_ = nh_.advertise<hexa_msgs::AllocationStatus>("allocation_status", 10);
    attitude_pub_ = nh_.advertise<hexa_msgs::AttitudeSetpoint>("attitude_setpoint", 10);
    position_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("position_setpoint", 10);
    sub_ = nh_.subscribe("markers", 100, &MarkersNodeletTest::onMarkers, this);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
    while ((state_pub_.getNumSubscribers() == 0 || status_pub_.getNumSubscribers() == 0 ||
            attitude_pub_.getNumSubscribers() == 0 || position_pub_.getNumSubscribers() == 0 ||
            sub_.getNumPublishers() == 0) &&
           ros::WallTime::now() < deadline) {
      ros::WallDuration(0.05).sleep();
    }
    ASSERT_GT(state_pub_.getNumSubscribers(), 0u) << "hexa_rviz/Markers did not come up";
    ASSERT_GT(sub_.getNumPublishers(), 0u);
  }

  void onMarkers(const MarkerArray::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    last_ = msg;
    ++received_;
  }

  MarkerArray::ConstPtr last() {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_;
  }

  static hexa_msgs::PlantState hover(double t, double z) {
    hexa_msgs::PlantState s;
    s.header.stamp = ros::Time(t);
    s.header.frame_id = "world";
    s.step = static_cast<uint64_t>(t * 1000.0);
    s.position.z = z;
    s.orientation.w = 1.0;
    s.rotor_speeds.assign(6, 3795.0);
    return s;
  }

  // Waits until a marker array arrives whose rotor 1 hub sits at height z.
  MarkerArray::ConstPtr waitForHeight(double z, double timeout = 20.0) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
    while (ros::WallTime::now() < deadline) {
      auto m = last();
      if (m) {
        const Marker* r1 = find(*m, "rotors", 0);
        if (r1 && std::abs(r1->pose.position.z - z) < 1e-9) return m;
      }
      ros::WallDuration(0.02).sleep();
    }
    return nullptr;
  }

  static const Marker* find(const MarkerArray& a, const std::string& ns, int id) {
    for (const auto& m : a.markers) {
      if (m.ns == ns && m.id == id) return &m;
    }
    return nullptr;
  }

  ros::NodeHandle nh_;
  ros::Publisher state_pub_, status_pub_, attitude_pub_, position_pub_;
  ros::Subscriber sub_;
  std::mutex mutex_;
  MarkerArray::ConstPtr last_;
  std::atomic<int> received_{0};
};

TEST_F(MarkersNodeletTest, DrawsVehicleRotorHealthGhostAndTrail) {
  hexa_msgs::AllocationStatus status;
  status.rotor_saturated = {false, true, false, false, false, false};
  status.rotor_efficiency = {0.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  status_pub_.publish(status);
  hexa_msgs::AttitudeSetpoint sp;
  sp.roll = 0.2;
  sp.altitude = 2.0;
  attitude_pub_.publish(sp);
  geometry_msgs::PoseStamped pos;
  pos.header.frame_id = "world";
  pos.pose.position.x = 1.0;
  pos.pose.position.z = 2.0;  // orientation all zero: no heading given
  position_pub_.publish(pos);
  ros::WallDuration(0.5).sleep();  // setpoints and status first
  for (int k = 0; k < 50; ++k) {
    auto s = hover(10.0 + 0.02 * k, 2.0);
    s.position.x = 0.01 * k;
    state_pub_.publish(s);
    ros::WallDuration(0.002).sleep();
  }
  auto s = hover(11.0, 2.0);
  s.position.x = 0.5;
  state_pub_.publish(s);
  ros::WallDuration(0.5).sleep();
  const auto m = last();
  ASSERT_TRUE(m);

  for (const auto& marker : m->markers) EXPECT_EQ(marker.header.frame_id, "world") << marker.ns;
  for (int i = 0; i < 6; ++i) {
    const Marker* r = find(*m, "rotors", i);
    ASSERT_TRUE(r) << "rotor " << i + 1;
    EXPECT_EQ(r->type, Marker::CYLINDER);
    ASSERT_TRUE(find(*m, "arms", i));
    ASSERT_TRUE(find(*m, "labels", i));
  }
  // Rotor 1 (right) of a level vehicle at (0.5, 0, 2): world (0.5, -0.5, 2). Black, no arrow.
  const Marker* r1 = find(*m, "rotors", 0);
  EXPECT_NEAR(r1->pose.position.x, 0.5, 1e-9);
  EXPECT_NEAR(r1->pose.position.y, -0.5, 1e-9);
  EXPECT_NEAR(r1->pose.position.z, 2.0, 1e-9);
  EXPECT_LT(r1->color.r + r1->color.g + r1->color.b, 0.2);
  EXPECT_EQ(find(*m, "thrust", 0)->action, Marker::DELETE);
  EXPECT_EQ(find(*m, "labels", 0)->text, "1 failed");
  // Rotor 2 saturated: red.
  const Marker* r2 = find(*m, "rotors", 1);
  EXPECT_GT(r2->color.r, 0.9);
  EXPECT_LT(r2->color.g + r2->color.b, 0.1);
  EXPECT_EQ(find(*m, "labels", 1)->text, "2 sat");
  // Rotor 3 normal at hover: neither red nor black; its thrust arrow points up.
  const Marker* r3 = find(*m, "rotors", 2);
  EXPECT_GT(r3->color.g, 0.5);
  const Marker* t3 = find(*m, "thrust", 2);
  ASSERT_EQ(t3->action, Marker::ADD);
  ASSERT_EQ(t3->points.size(), 2u);
  EXPECT_GT(t3->points[1].z - t3->points[0].z, 0.1);
  // Ghost: 6 arms + nose as line pairs, at the vehicle, rolled by 0.2 rad (rotor 1 end lower).
  const Marker* ghost = find(*m, "attitude_setpoint", 0);
  ASSERT_TRUE(ghost);
  ASSERT_EQ(ghost->type, Marker::LINE_LIST);
  ASSERT_EQ(ghost->points.size(), 14u);
  EXPECT_NEAR(ghost->points[0].x, 0.5, 1e-9);
  EXPECT_NEAR(ghost->points[1].z, 2.0 - 0.5 * std::sin(0.2), 1e-9);
  // Position setpoint: sphere, no heading arrow (zero quaternion).
  const Marker* p = find(*m, "position_setpoint", 0);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->action, Marker::ADD);
  EXPECT_NEAR(p->pose.position.x, 1.0, 1e-12);
  EXPECT_EQ(find(*m, "position_setpoint_heading", 0)->action, Marker::DELETE);
  // Trail: bounded by ~trail_length = 50 of the 51 states, oldest first, ends at the vehicle.
  const Marker* trail = find(*m, "trail", 0);
  ASSERT_TRUE(trail);
  ASSERT_EQ(trail->type, Marker::LINE_STRIP);
  EXPECT_GE(trail->points.size(), 20u);
  EXPECT_LE(trail->points.size(), 50u);
  EXPECT_NEAR(trail->points.back().x, 0.5, 1e-9);
  EXPECT_LT(trail->points.front().x, trail->points.back().x);
}

TEST_F(MarkersNodeletTest, BadInputIsCountedAndSkipped) {
  state_pub_.publish(hover(20.0, 3.0));
  ASSERT_TRUE(waitForHeight(3.0)) << "no markers for a valid state";

  auto nan_pose = hover(20.1, 4.0);
  nan_pose.position.x = std::nan("");
  state_pub_.publish(nan_pose);
  auto short_speeds = hover(20.2, 4.0);
  short_speeds.rotor_speeds.resize(4);
  state_pub_.publish(short_speeds);
  auto bad_quaternion = hover(20.3, 4.0);
  bad_quaternion.orientation.w = 0.0;
  state_pub_.publish(bad_quaternion);
  auto negative_speed = hover(20.4, 4.0);
  negative_speed.rotor_speeds[2] = -1.0;
  state_pub_.publish(negative_speed);
  hexa_msgs::AllocationStatus short_status;
  short_status.rotor_saturated = {false, false};
  short_status.rotor_efficiency = {1.0, 1.0};
  status_pub_.publish(short_status);
  hexa_msgs::AttitudeSetpoint nan_setpoint;
  nan_setpoint.yaw = std::nan("");
  attitude_pub_.publish(nan_setpoint);
  ros::WallDuration(1.0).sleep();

  // None of them moved the vehicle; the status label counts them.
  const auto m = last();
  ASSERT_TRUE(m);
  EXPECT_NEAR(find(*m, "rotors", 0)->pose.position.z, 3.0, 1e-9);
  const Marker* label = find(*m, "status", 0);
  ASSERT_TRUE(label);
  EXPECT_NE(label->text.find("inputs ignored"), std::string::npos) << label->text;
  for (const auto& marker : m->markers) {
    for (const auto& pt : marker.points) {
      EXPECT_TRUE(std::isfinite(pt.x) && std::isfinite(pt.y) && std::isfinite(pt.z));
    }
    EXPECT_TRUE(std::isfinite(marker.pose.position.x) && std::isfinite(marker.pose.position.y) &&
                std::isfinite(marker.pose.position.z));
  }
  // Still alive: a valid state is drawn again.
  state_pub_.publish(hover(21.0, 5.0));
  EXPECT_TRUE(waitForHeight(5.0)) << "nodelet stopped drawing after bad input";
}

TEST_F(MarkersNodeletTest, PublishesAtTheWallRateNotPerState) {
  state_pub_.publish(hover(30.0, 1.0));
  ASSERT_TRUE(waitForHeight(1.0));
  const int before = received_;
  int states = 0;
  const ros::WallTime start = ros::WallTime::now();
  while (ros::WallTime::now() - start < ros::WallDuration(2.0)) {
    state_pub_.publish(hover(31.0 + 0.001 * states, 1.0));
    ++states;
    ros::WallDuration(0.002).sleep();
  }
  ros::WallDuration(0.3).sleep();
  const int arrays = received_ - before;
  // ~rate = 20 Hz for 2.3 s: about 46 arrays, for some 700+ states.
  EXPECT_GT(states, 300);
  EXPECT_GE(arrays, 5);
  EXPECT_LE(arrays, 60);
}

TEST(MarkersNodeletStartup, MissingVehicleFileIsALoudError) {
  const std::string log = "/tmp/hexa_rviz_no_vehicle_file_" + std::to_string(::getpid()) + ".log";
  const std::string cmd =
      "timeout 60 rosrun nodelet nodelet standalone hexa_rviz/Markers "
      "__name:=markers_without_vehicle_file __ns:=/startup_test > " +
      log + " 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 0) << "the nodelet started without a vehicle file";
  EXPECT_NE(WEXITSTATUS(status), 124) << "the nodelet kept running without a vehicle file";
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("vehicle_file"), std::string::npos) << text.str();
  std::remove(log.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_markers_nodelet");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return result;
}
