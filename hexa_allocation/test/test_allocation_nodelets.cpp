// rostest: hexa_allocation/Allocation and hexa_allocation/MotorController in one manager.
// The test plays the rate controller (torque_thrust, carrying the state it answers, as the rate
// stage sends it) and checks the lockstep answers and the handling of bad input.
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <vector>

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <dynamic_reconfigure/client.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include "hexa_allocation/AllocationConfig.h"
#include "hexa_allocation/MotorControllerConfig.h"
#include "hexa_msgs/AllocationStatus.h"
#include "hexa_msgs/MotorCommand.h"
#include "hexa_msgs/PlantState.h"
#include "hexa_msgs/RotorFault.h"
#include "hexa_msgs/RotorSpeeds.h"
#include "hexa_msgs/TorqueThrust.h"

namespace {

// hexa_x_paper (the launch file's airframe): 6 rotors, hover 3795 rad/s, speed_max 6000.
constexpr int kRotors = 6;
constexpr double kMass = 6.08, kGravity = 9.81;
constexpr double kSpeedMin = 200.0, kSpeedMax = 6000.0;
constexpr double kDt = 0.002;

class Harness {
 public:
  Harness() {
    ros::NodeHandle nh;  // namespace /hexa (the test node runs in the group)
    demand_pub_ = nh.advertise<hexa_msgs::TorqueThrust>("torque_thrust", 100);
    fault_pub_ = nh.advertise<hexa_msgs::RotorFault>("rotor_fault", 10);
    speeds_pub_ = nh.advertise<hexa_msgs::RotorSpeeds>("rotor_speed_cmd", 100);
    subs_.push_back(nh.subscribe("rotor_speed_cmd", 100, &Harness::onSpeeds, this));
    subs_.push_back(nh.subscribe("motor_cmd", 100, &Harness::onMotor, this));
    subs_.push_back(nh.subscribe("allocation_status", 100, &Harness::onStatus, this));
    subs_.push_back(nh.subscribe("motor_status", 10, &Harness::onMotorStatus, this));
  }

  bool waitForGraph(double timeout) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
    while (ros::WallTime::now() < end) {
      bool ok = demand_pub_.getNumSubscribers() > 0 && fault_pub_.getNumSubscribers() > 0 &&
                speeds_pub_.getNumSubscribers() > 0;
      for (auto& s : subs_) ok = ok && s.getNumPublishers() > 0;
      // rotor_speed_cmd has two publishers (the allocation and this test).
      ok = ok && subs_[0].getNumPublishers() >= 2;
      if (ok) return true;
      ros::WallDuration(0.05).sleep();
    }
    return false;
  }

  static ros::Time stampOf(std::uint64_t step) { return ros::Time(100.0 + step * kDt); }

  // The state of `step` that the demands carry (the plant's, passed on by the rate stage).
  static hexa_msgs::PlantState stateOf(std::uint64_t step, ros::Time stamp = ros::Time()) {
    hexa_msgs::PlantState s;
    s.header.stamp = stamp.isZero() ? stampOf(step) : stamp;
    s.header.frame_id = "world";
    s.step = step;
    s.orientation.w = 1.0;
    s.rotor_speeds.assign(kRotors, 3795.0);
    return s;
  }

  // The first demand of a test that does not follow the previous test's last step: the motor
  // controller refuses a state that jumps ahead until it sees it twice (the plant's republish,
  // which the stages above answer again); here the repeat is sent at once.
  void restartWith(std::uint64_t step, double thrust, double tx, double ty, double tz) {
    publishDemand(step, thrust, tx, ty, tz);
    publishDemand(step, thrust, tx, ty, tz);
  }

  // `stamp`: the step's own by default (a forged step's stamp must be given).
  void publishDemand(std::uint64_t step, double thrust, double tx, double ty, double tz,
                     ros::Time stamp = ros::Time()) {
    auto d = boost::make_shared<hexa_msgs::TorqueThrust>();
    d->header.stamp = stamp.isZero() ? stampOf(step) : stamp;
    d->header.frame_id = "base_link";
    d->step = step;
    d->thrust = thrust;
    d->torque.x = tx;
    d->torque.y = ty;
    d->torque.z = tz;
    d->state = stateOf(step, d->header.stamp);
    demand_pub_.publish(d);
  }

  void publishSpeeds(std::uint64_t step, const std::vector<double>& speeds) {
    auto m = boost::make_shared<hexa_msgs::RotorSpeeds>();
    m->header.stamp = stampOf(step);
    m->header.frame_id = "test";  // lets onSpeeds tell this test's messages apart
    m->step = step;
    m->speeds = speeds;
    m->state = stateOf(step);
    speeds_pub_.publish(m);
  }

  void publishFault(int rotor, double efficiency) {
    hexa_msgs::RotorFault f;
    f.rotor = static_cast<std::uint8_t>(rotor);
    f.efficiency = efficiency;
    fault_pub_.publish(f);
  }

  // Waits until motor_cmd `step` (and, if wanted, rotor_speed_cmd / allocation_status) arrived.
  bool waitForStep(std::uint64_t step, bool allocation, double timeout = 5.0) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
    while (ros::WallTime::now() < end) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (motor_.count(step) && (!allocation || (speeds_.count(step) && status_.count(step)))) {
          return true;
        }
      }
      ros::WallDuration(0.001).sleep();
    }
    return false;
  }

  std::mutex mutex_;
  std::map<std::uint64_t, std::vector<hexa_msgs::RotorSpeeds::ConstPtr>> speeds_;
  std::map<std::uint64_t, std::vector<hexa_msgs::MotorCommand::ConstPtr>> motor_;
  std::map<std::uint64_t, std::vector<hexa_msgs::AllocationStatus::ConstPtr>> status_;
  diagnostic_msgs::DiagnosticStatus::ConstPtr motor_status_;

 private:
  void onSpeeds(const hexa_msgs::RotorSpeeds::ConstPtr& m) {
    if (m->header.frame_id == "test") return;
    std::lock_guard<std::mutex> lock(mutex_);
    speeds_[m->step].push_back(m);
  }
  void onMotor(const hexa_msgs::MotorCommand::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    motor_[m->step].push_back(m);
  }
  void onStatus(const hexa_msgs::AllocationStatus::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    status_[m->step].push_back(m);
  }
  void onMotorStatus(const diagnostic_msgs::DiagnosticStatus::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    motor_status_ = m;
  }

  ros::Publisher demand_pub_, fault_pub_, speeds_pub_;
  std::vector<ros::Subscriber> subs_;
};

void expectSaneThrottle(const hexa_msgs::MotorCommand& m) {
  ASSERT_EQ(m.throttle.size(), static_cast<std::size_t>(kRotors));
  for (double u : m.throttle) {
    EXPECT_TRUE(std::isfinite(u));
    EXPECT_GE(u, 0.0);
    EXPECT_LE(u, 1.0);
  }
}

std::string diagValue(const diagnostic_msgs::DiagnosticStatus& s, const std::string& key) {
  for (const auto& kv : s.values) {
    if (kv.key == key) return kv.value;
  }
  return "";
}

class AllocationNodelets : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { harness_ = new Harness(); }
  static void TearDownTestSuite() { delete harness_; }
  static Harness* harness_;
};
Harness* AllocationNodelets::harness_ = nullptr;

const double kHover = kMass * kGravity;

}  // namespace

// The tests share one graph and run in order (gtest runs them in declaration order).
TEST_F(AllocationNodelets, AnswersEveryStepExactlyOnce) {
  Harness& h = *harness_;
  ASSERT_TRUE(h.waitForGraph(20.0)) << "nodelets did not come up";
  const std::uint64_t first = 1, last = 200;
  for (std::uint64_t k = first; k <= last; ++k) {
    h.publishDemand(k, kHover, 0.1 * std::sin(0.1 * k), -0.05, 0.02);
    ASSERT_TRUE(h.waitForStep(k, true)) << "no answer to step " << k;
  }
  ros::WallDuration(0.5).sleep();  // late duplicates would show up here
  std::lock_guard<std::mutex> lock(h.mutex_);
  for (std::uint64_t k = first; k <= last; ++k) {
    ASSERT_EQ(h.speeds_[k].size(), 1u) << "step " << k;
    ASSERT_EQ(h.motor_[k].size(), 1u) << "step " << k;
    ASSERT_EQ(h.status_[k].size(), 1u) << "step " << k;
    const auto& s = *h.speeds_[k].front();
    EXPECT_EQ(s.header.stamp, Harness::stampOf(k));
    EXPECT_EQ(h.motor_[k].front()->header.stamp, Harness::stampOf(k));
    // The lockstep path: the command carries the demand's state on to the motor controller, and
    // the allocation's saturation flags on to the plant.
    EXPECT_EQ(s.state, Harness::stateOf(k));
    EXPECT_EQ(s.allocation_saturated, h.status_[k].front()->axis_saturated);
    EXPECT_EQ(h.motor_[k].front()->allocation_saturated, s.allocation_saturated);
    ASSERT_EQ(s.speeds.size(), static_cast<std::size_t>(kRotors));
    for (double w : s.speeds) {
      EXPECT_GE(w, kSpeedMin);
      EXPECT_LE(w, kSpeedMax);
    }
    expectSaneThrottle(*h.motor_[k].front());
    const auto& st = *h.status_[k].front();
    EXPECT_NEAR(st.achieved_thrust, kHover, 1e-9);
    EXPECT_NEAR(st.achieved_torque.x, 0.1 * std::sin(0.1 * k), 1e-9);
    EXPECT_EQ(st.rejected_inputs, 0u);
    EXPECT_EQ(st.strategy, "prioritized");
  }
}

TEST_F(AllocationNodelets, BadDemandsNeverReachTheMotors) {
  Harness& h = *harness_;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::uint64_t k = 300;
  h.restartWith(k, kHover, 0.2, 0.0, 0.0);  // last valid demand
  ASSERT_TRUE(h.waitForStep(k, true));
  std::vector<double> valid;
  {
    std::lock_guard<std::mutex> lock(h.mutex_);
    valid = h.speeds_[k].front()->speeds;
  }
  struct Bad {
    double thrust, tx, ty, tz;
  };
  const std::vector<Bad> bad = {{nan, 0, 0, 0},      {kHover, inf, 0, 0}, {kHover, 0, -inf, 0},
                                {kHover, 0, 0, nan}, {1e6, 0, 0, 0},      {kHover, 1e5, 0, 0},
                                {-1e6, 0, 0, 0}};
  for (const Bad& b : bad) {
    ++k;
    h.publishDemand(k, b.thrust, b.tx, b.ty, b.tz);
    ASSERT_TRUE(h.waitForStep(k, true)) << "no answer to bad step " << k;
  }
  std::lock_guard<std::mutex> lock(h.mutex_);
  for (std::uint64_t j = 301; j <= k; ++j) {
    ASSERT_EQ(h.speeds_[j].size(), 1u);
    ASSERT_EQ(h.motor_[j].size(), 1u);
    // Safe output: the last valid demand's allocation, held.
    const auto& s = h.speeds_[j].front()->speeds;
    ASSERT_EQ(s.size(), valid.size());
    for (std::size_t i = 0; i < s.size(); ++i) EXPECT_DOUBLE_EQ(s[i], valid[i]) << "step " << j;
    expectSaneThrottle(*h.motor_[j].front());
    const auto& st = *h.status_[j].front();
    EXPECT_EQ(st.rejected_inputs, j - 300) << "step " << j;
    EXPECT_TRUE(std::isfinite(st.demanded_thrust));
    EXPECT_NEAR(st.demanded_torque.x, 0.2, 1e-12);
  }
}

TEST_F(AllocationNodelets, BadSpeedCommandsAreReplacedNotForwarded) {
  Harness& h = *harness_;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Steps answered by this test's own (bad) rotor_speed_cmd, no torque_thrust.
  const std::vector<std::vector<double>> bad = {std::vector<double>(5, 3000.0),
                                                std::vector<double>(7, 3000.0),
                                                {3000, nan, 3000, 3000, 3000, 3000},
                                                {}};
  std::uint64_t k = 400;
  for (const auto& speeds : bad) {
    ++k;
    h.publishSpeeds(k, speeds);
    if (k == 401) h.publishSpeeds(k, speeds);  // the repeat a restart needs (restartWith)
    ASSERT_TRUE(h.waitForStep(k, false)) << "no motor_cmd for step " << k;
  }
  {
    std::lock_guard<std::mutex> lock(h.mutex_);
    // 401: the first copy jumped ahead, the repeat resynchronised, and a resync is answered twice
    // (the pair goes on, so a stage below resynchronises in the same republish).
    for (std::uint64_t j = 401; j <= k; ++j) {
      ASSERT_EQ(h.motor_[j].size(), j == 401 ? 2u : 1u);
      expectSaneThrottle(*h.motor_[j].front());
    }
    EXPECT_EQ(h.motor_[401].front()->throttle, h.motor_[401].back()->throttle);
  }
  // The motor controller's 1 Hz status counts them.
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(5.0);
  std::string rejected;
  while (ros::WallTime::now() < end) {
    {
      std::lock_guard<std::mutex> lock(h.mutex_);
      if (h.motor_status_) rejected = diagValue(*h.motor_status_, "rejected_commands");
    }
    if (rejected == "4") break;
    ros::WallDuration(0.05).sleep();
  }
  EXPECT_EQ(rejected, "4");
}

TEST_F(AllocationNodelets, RotorFaultFromTopic) {
  Harness& h = *harness_;
  h.publishFault(1, 0.0);
  h.publishFault(9, 0.5);  // refused: no rotor 9
  ros::WallDuration(0.5).sleep();
  const std::uint64_t k = 500;
  // Zero roll torque: rotor 2 (opposite the failed one) would have to stop for zero yaw.
  h.restartWith(k, kHover, 0.0, -0.2, 0.0);
  ASSERT_TRUE(h.waitForStep(k, true));
  std::lock_guard<std::mutex> lock(h.mutex_);
  const auto& s = h.speeds_[k].front()->speeds;
  EXPECT_EQ(s[0], 0.0);
  const auto& st = *h.status_[k].front();
  ASSERT_EQ(st.rotor_efficiency.size(), 6u);
  EXPECT_EQ(st.rotor_efficiency[0], 0.0);
  for (int i = 1; i < 6; ++i) EXPECT_EQ(st.rotor_efficiency[i], 1.0);
  EXPECT_FALSE(st.axis_controllable[hexa_msgs::AllocationStatus::AXIS_YAW]);
  EXPECT_TRUE(st.axis_controllable[hexa_msgs::AllocationStatus::AXIS_ROLL]);
  EXPECT_TRUE(st.axis_saturated[hexa_msgs::AllocationStatus::AXIS_YAW]);
  EXPECT_NEAR(st.achieved_thrust, kHover, 1e-9);
  EXPECT_NEAR(st.achieved_torque.x, 0.0, 1e-9);
  EXPECT_NEAR(st.achieved_torque.y, -0.2, 1e-9);
  EXPECT_LT(st.achieved_torque.z, 0.0);
  expectSaneThrottle(*h.motor_[k].front());
}

TEST_F(AllocationNodelets, ReconfigureShowsWhatIsInForce) {
  dynamic_reconfigure::Client<hexa_allocation::AllocationConfig> client("allocation");
  hexa_allocation::AllocationConfig cfg;
  ASSERT_TRUE(client.getCurrentConfiguration(cfg, ros::Duration(5.0)));
  EXPECT_EQ(cfg.strategy, "prioritized");
  // Every strategy of the registry is selectable live.
  for (const char* name : {"sequential_desaturation", "wls", "airmode", "prioritized"}) {
    cfg.strategy = name;
    ASSERT_TRUE(client.setConfiguration(cfg));
    hexa_allocation::AllocationConfig shown;
    ASSERT_TRUE(client.getCurrentConfiguration(shown, ros::Duration(5.0)));
    EXPECT_EQ(shown.strategy, name);
  }
  cfg.strategy = "pseudo_inverse";
  cfg.yaw_margin = 5.0;  // beyond the .cfg bound [0, 1]
  ASSERT_TRUE(client.setConfiguration(cfg));
  hexa_allocation::AllocationConfig now;
  ASSERT_TRUE(client.getCurrentConfiguration(now, ros::Duration(5.0)));
  EXPECT_EQ(now.strategy, "pseudo_inverse");
  EXPECT_DOUBLE_EQ(now.yaw_margin, 1.0);
  cfg = now;
  cfg.strategy = "no_such_strategy";
  ASSERT_TRUE(client.setConfiguration(cfg));
  ASSERT_TRUE(client.getCurrentConfiguration(now, ros::Duration(5.0)));
  EXPECT_EQ(now.strategy, "pseudo_inverse");  // refused, previous one kept and shown

  Harness& h = *harness_;
  const std::uint64_t k = 600;
  h.restartWith(k, kHover, 0.0, 0.0, 0.0);
  ASSERT_TRUE(h.waitForStep(k, true));
  std::lock_guard<std::mutex> lock(h.mutex_);
  EXPECT_EQ(h.status_[k].front()->strategy, "pseudo_inverse");
  EXPECT_EQ(h.status_[k].front()->rotor_efficiency[0], 0.0);  // fault survives the switch

  dynamic_reconfigure::Client<hexa_allocation::MotorControllerConfig> motor("motor_controller");
  hexa_allocation::MotorControllerConfig mc;
  ASSERT_TRUE(motor.getCurrentConfiguration(mc, ros::Duration(5.0)));
  EXPECT_EQ(mc.mode, "pid");
  mc.kp = -3.0;  // below the bound
  mc.mode = "open_loop";
  ASSERT_TRUE(motor.setConfiguration(mc));
  ASSERT_TRUE(motor.getCurrentConfiguration(mc, ros::Duration(5.0)));
  EXPECT_EQ(mc.kp, 0.0);
  EXPECT_EQ(mc.mode, "open_loop");
}

TEST_F(AllocationNodelets, OpenLoopModeStillAnswersEveryStep) {
  Harness& h = *harness_;
  for (std::uint64_t k = 700; k < 750; ++k) {
    if (k == 700) h.publishDemand(k, kHover, 0.0, 0.0, 0.0);  // the restart's repeat
    h.publishDemand(k, kHover, 0.0, 0.0, 0.0);
    ASSERT_TRUE(h.waitForStep(k, true));
  }
  ros::WallDuration(0.3).sleep();
  std::lock_guard<std::mutex> lock(h.mutex_);
  for (std::uint64_t k = 700; k < 750; ++k) {
    ASSERT_EQ(h.motor_[k].size(), k == 700 ? 2u : 1u);  // 700: a resync, answered twice
    expectSaneThrottle(*h.motor_[k].front());
    // sigma = (omega - omega_b) / C_R exactly in open loop.
    const auto& w = h.speeds_[k].front()->speeds;
    for (int i = 1; i < kRotors; ++i) {
      EXPECT_NEAR(h.motor_[k].front()->throttle[i], (w[i] - 100.0) / 5900.0, 1e-12);
    }
  }
}

// A repeat of the last demand (the rate stage's re-send) gets the cached answer, and a rotor fault
// that arrived meanwhile waits for the next step; demands out of sequence (forged, stale) are
// answered with their own step and counted, and the motor controller's state guard drops them.
TEST_F(AllocationNodelets, RepeatsGetTheCachedAnswerOutOfSequenceDemandsAreCounted) {
  Harness& h = *harness_;
  const std::uint64_t k = 800;
  h.restartWith(k, kHover, 0.1, 0.0, 0.0);  // computed, then answered from the cache
  ASSERT_TRUE(h.waitForStep(k, true));
  hexa_msgs::AllocationStatus first;
  std::vector<double> first_speeds;
  {
    std::lock_guard<std::mutex> lock(h.mutex_);
    first = *h.status_[k].front();
    first_speeds = h.speeds_[k].front()->speeds;
    EXPECT_EQ(first.rotor_efficiency[2], 1.0);
  }
  h.publishFault(3, 0.5);                     // unstamped: from the next computed step
  ros::WallDuration(0.2).sleep();             // the fault must be waiting when the repeat comes
  h.publishDemand(k, kHover, 0.1, 0.0, 0.0);  // the rate stage's re-send of step k
  const auto answers = [&](std::uint64_t step) {
    std::lock_guard<std::mutex> lock(h.mutex_);
    return std::make_pair(h.speeds_[step].size(), h.status_[step].size());
  };
  const auto three = std::make_pair(std::size_t{3}, std::size_t{3});
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(5.0);
  while (answers(k) != three && ros::WallTime::now() < end) ros::WallDuration(0.001).sleep();
  ASSERT_EQ(answers(k), three) << "no re-sent answer";
  // Out of sequence: a forged step and an old one, answered with their step.
  const std::uint64_t forged = std::numeric_limits<std::uint64_t>::max();
  h.publishDemand(forged, kHover, 5.0, 0.0, 0.0, Harness::stampOf(k + 1));
  h.publishDemand(k - 1, kHover, 0.0, 0.0, 0.0);
  h.publishDemand(k + 1, kHover, 0.1, 0.0, 0.0);
  ASSERT_TRUE(h.waitForStep(k + 1, true));
  ros::WallDuration(0.3).sleep();  // late answers would show up here
  std::lock_guard<std::mutex> lock(h.mutex_);
  hexa_msgs::AllocationStatus resent = *h.status_[k].back();
  resent.header.seq = first.header.seq;  // set by the transport
  EXPECT_EQ(resent, first);              // the identical answer, fault not applied
  EXPECT_EQ(h.speeds_[k].back()->speeds, first_speeds);
  EXPECT_EQ(h.speeds_[forged].size(), 1u);
  EXPECT_EQ(h.speeds_[k - 1].size(), 1u);
  ASSERT_EQ(h.speeds_[k + 1].size(), 1u);
  const auto& st = *h.status_[k + 1].front();
  // k - 1 after the forged step, and k + 1 after k - 1: three out of sequence.
  EXPECT_EQ(st.out_of_sequence_demands, first.out_of_sequence_demands + 3);
  EXPECT_EQ(st.rotor_efficiency[2], 0.5);  // the fault, at the next computed step
  EXPECT_DOUBLE_EQ(st.demanded_torque.x, 0.1);
  // The motor controller computed each real step once (k: at the restart's repeat, a resync
  // answered twice, then from its cache at the re-send) and answered no forged one.
  EXPECT_EQ(h.motor_[k].size(), 3u);
  EXPECT_EQ(h.motor_[k + 1].size(), 1u);
  EXPECT_EQ(h.motor_.count(forged), 0u);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_allocation_nodelets");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return result;
}
