// rostest: bad motor commands, rotor speed commands, disturbances and rotor faults reach a
// plant in lockstep (real_time_factor 0). Each is rejected or clamped and counted in
// plant_status, the loop keeps running and every published state stays finite.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <geometry_msgs/WrenchStamped.h>
#include <ros/ros.h>
#include <boost/make_shared.hpp>

#include <hexa_msgs/MotorCommand.h>
#include <hexa_msgs/PlantState.h>
#include <hexa_msgs/PlantStatus.h>
#include <hexa_msgs/RotorFault.h>
#include <hexa_msgs/RotorSpeeds.h>

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint64_t kLastStep = 300;

bool finite(const hexa_msgs::PlantState& s) {
  auto ok3 = [](double x, double y, double z) {
    return std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
  };
  bool ok = ok3(s.position.x, s.position.y, s.position.z) &&
            ok3(s.velocity.x, s.velocity.y, s.velocity.z) &&
            ok3(s.velocity_body.x, s.velocity_body.y, s.velocity_body.z) &&
            ok3(s.acceleration.x, s.acceleration.y, s.acceleration.z) &&
            ok3(s.euler.x, s.euler.y, s.euler.z) &&
            ok3(s.angular_velocity.x, s.angular_velocity.y, s.angular_velocity.z) &&
            ok3(s.orientation.x, s.orientation.y, s.orientation.z) &&
            std::isfinite(s.orientation.w);
  for (double w : s.rotor_speeds) ok = ok && std::isfinite(w) && w >= 0.0;
  for (double t : s.throttle) ok = ok && std::isfinite(t) && t >= 0.0 && t <= 1.0;
  return ok;
}

// Drives one plant: answers each state with the scripted (possibly bad) command.
template <class Cmd>
class Driver {
 public:
  using Script = std::function<void(std::uint64_t step, int n, ros::Publisher& pub)>;
  Driver(ros::NodeHandle& nh, const std::string& ns, const std::string& cmd_topic, Script script)
      : script_(std::move(script)) {
    pub_ = nh.advertise<Cmd>(ns + "/" + cmd_topic, 20);
    sub_ = nh.subscribe(ns + "/state", 100, &Driver::stateCallback, this);
    status_sub_ = nh.subscribe(ns + "/plant_status", 10, &Driver::statusCallback, this);
  }
  const std::map<std::uint64_t, hexa_msgs::PlantState::ConstPtr>& states() const { return states_; }
  hexa_msgs::PlantStatus::ConstPtr status() const { return status_; }
  bool done() const { return status_ && status_->step >= kLastStep && states_.count(kLastStep); }
  std::uint64_t repeats() const { return repeats_; }  // states received again (republished)

 private:
  void stateCallback(const hexa_msgs::PlantState::ConstPtr& s) {
    // A republished state means our answer was lost (e.g. sent before the plant had connected
    // to our new publisher): answer it again. The plant sends a republish twice, so a second
    // answer may reach it after the first was used: a stale command (counted by the plant).
    if (states_.count(s->step)) ++repeats_;
    states_[s->step] = s;
    if (s->step < kLastStep) script_(s->step, static_cast<int>(s->rotor_speeds.size()), pub_);
  }
  void statusCallback(const hexa_msgs::PlantStatus::ConstPtr& s) { status_ = s; }

  Script script_;
  ros::Publisher pub_;
  ros::Subscriber sub_, status_sub_;
  std::map<std::uint64_t, hexa_msgs::PlantState::ConstPtr> states_;
  std::uint64_t repeats_ = 0;
  hexa_msgs::PlantStatus::ConstPtr status_;
};

template <class D>
void spinUntilDone(D& a, D* b = nullptr) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (ros::ok() && !(a.done() && (!b || b->done())) && ros::WallTime::now() < deadline) {
    ros::spinOnce();
    ros::WallDuration(0.0005).sleep();
  }
}

void publishThrottle(ros::Publisher& pub, std::uint64_t step, const std::vector<double>& throttle) {
  auto m = boost::make_shared<hexa_msgs::MotorCommand>();
  m->step = step;
  m->throttle = throttle;
  pub.publish(m);
}

}  // namespace

TEST(PlantBadInput, MotorCommandsAreRejectedOrClampedAndCounted) {
  ros::NodeHandle nh;
  ros::Publisher disturbance =
      nh.advertise<geometry_msgs::WrenchStamped>("throttle/disturbance", 10, true);
  ros::Publisher fault = nh.advertise<hexa_msgs::RotorFault>("throttle/rotor_fault", 10, true);
  // Command of step k: 0.7 on every motor, except the scripted bad ones.
  Driver<hexa_msgs::MotorCommand> driver(
      nh, "throttle", "motor_cmd", [&](std::uint64_t k, int n, ros::Publisher& pub) {
        std::vector<double> good(n, 0.7);
        std::vector<double> bad = good;
        switch (k) {
          case 50:
            bad[2] = kNaN;
            publishThrottle(pub, k, bad);
            break;  // rejected
          case 51:
            bad[0] = kInf;
            publishThrottle(pub, k, bad);
            break;  // rejected
          case 52:
            bad[4] = -kInf;
            publishThrottle(pub, k, bad);
            break;  // rejected
          case 53:
            publishThrottle(pub, k, std::vector<double>(n - 1, 0.7));
            break;  // rejected: length
          case 54:
            publishThrottle(pub, k, std::vector<double>(n + 3, 0.7));
            break;  // rejected: length
          case 55:
            bad[1] = 1.5;
            bad[3] = -0.2;
            publishThrottle(pub, k, bad);
            break;  // clamped
          case 56:
            bad[5] = 1e300;
            publishThrottle(pub, k, bad);
            break;  // clamped
          case 57:
            publishThrottle(pub, k + 1000, good);  // stale: a step not published yet
            publishThrottle(pub, k - 10, good);    // stale: an old step
            publishThrottle(pub, k, good);
            break;
          case 100: {
            // Bad disturbances (rejected, the last good one stays) and bad rotor faults.
            geometry_msgs::WrenchStamped w;
            w.wrench.force.x = kNaN;
            disturbance.publish(w);
            w.wrench.force.x = 1e9;
            disturbance.publish(w);
            hexa_msgs::RotorFault f;
            f.rotor = 0;
            f.efficiency = 0.5;
            fault.publish(f);
            f.rotor = 1;
            f.efficiency = kNaN;
            fault.publish(f);
            publishThrottle(pub, k, good);
            break;
          }
          default:
            publishThrottle(pub, k, good);
        }
      });
  spinUntilDone(driver);
  ASSERT_TRUE(driver.done()) << "reached " << driver.states().size() << " states";
  ASSERT_EQ(driver.states().size(), kLastStep + 1);
  for (const auto& s : driver.states()) ASSERT_TRUE(finite(*s.second)) << "step " << s.first;

  const hexa_msgs::PlantStatus& st = *driver.status();
  EXPECT_EQ(st.commands_rejected, 5u);
  EXPECT_EQ(st.commands_clamped, 2u);
  // The two scripted ones, plus at most one per answer to a republished copy of a state.
  EXPECT_GE(st.commands_stale, 2u);
  EXPECT_LE(st.commands_stale, 2u + driver.repeats());
  EXPECT_EQ(st.commands_accepted, kLastStep - 5);
  EXPECT_TRUE(st.lockstep);

  // Rejected commands held the previous throttle (zero-order hold); clamped ones were clamped.
  EXPECT_EQ(driver.states().at(51)->throttle, std::vector<double>(6, 0.7));
  const std::vector<double> clamped{0.7, 1.0, 0.7, 0.0, 0.7, 0.7};
  EXPECT_EQ(driver.states().at(56)->throttle, clamped);
  EXPECT_EQ(driver.states().at(57)->throttle[5], 1.0);
  // Nothing absurd happened to the vehicle: it climbs at 0.7 throttle.
  const hexa_msgs::PlantState& last = *driver.states().at(kLastStep);
  EXPECT_GT(last.position.z, 0.0);
  EXPECT_LT(std::abs(last.velocity.x) + std::abs(last.velocity.y), 0.1);
}

TEST(PlantBadInput, RotorSpeedBypassFollowsAndRejectsBadSpeeds) {
  ros::NodeHandle nh;
  const double hover = 3795.6496837483742;  // sqrt(m g / (6 c_T)) of hexa_x_paper
  Driver<hexa_msgs::RotorSpeeds> driver(
      nh, "speed", "rotor_speed_cmd", [&](std::uint64_t k, int n, ros::Publisher& pub) {
        auto m = boost::make_shared<hexa_msgs::RotorSpeeds>();
        m->step = k;
        m->speeds.assign(n, hover);
        if (k == 20) m->speeds[1] = kNaN;   // rejected
        if (k == 21) m->speeds.resize(3);   // rejected
        if (k == 22) m->speeds[0] = -50.0;  // clamped to omega_b (what throttle 0 reaches)
        if (k == 23) m->speeds[0] = 1e7;    // clamped to omega_b + C_R
        pub.publish(m);
      });
  spinUntilDone(driver);
  ASSERT_TRUE(driver.done());
  for (const auto& s : driver.states()) ASSERT_TRUE(finite(*s.second)) << "step " << s.first;
  const hexa_msgs::PlantStatus& st = *driver.status();
  EXPECT_EQ(st.commands_rejected, 2u);
  EXPECT_EQ(st.commands_clamped, 2u);
  // Ideal motors (set in the launch file): the speeds are the command, exactly.
  EXPECT_EQ(driver.states().at(5)->rotor_speeds, std::vector<double>(6, hover));
  EXPECT_EQ(driver.states().at(21)->rotor_speeds, std::vector<double>(6, hover));  // held
  EXPECT_EQ(driver.states().at(23)->rotor_speeds[0], 100.0);                       // omega_b
  EXPECT_EQ(driver.states().at(24)->rotor_speeds[0], 6000.0);                      // omega_b + C_R
  EXPECT_TRUE(driver.states().at(5)->throttle.empty());  // motors bypassed
}

TEST(PlantFreeRunning, HoldsTheLastCommandAndCountsMissedDeadlines) {
  ros::NodeHandle nh;
  hexa_msgs::PlantStatus::ConstPtr status;
  bool answer = false;
  std::uint64_t last_state_step = 0;
  ros::Publisher pub = nh.advertise<hexa_msgs::MotorCommand>("free/motor_cmd", 10);
  ros::Subscriber status_sub = nh.subscribe<hexa_msgs::PlantStatus>(
      "free/plant_status", 10, [&](const hexa_msgs::PlantStatus::ConstPtr& s) { status = s; });
  ros::Subscriber state_sub = nh.subscribe<hexa_msgs::PlantState>(
      "free/state", 100, [&](const hexa_msgs::PlantState::ConstPtr& s) {
        ASSERT_TRUE(finite(*s));
        last_state_step = s->step;
        if (answer) publishThrottle(pub, s->step, std::vector<double>(s->rotor_speeds.size(), 0.4));
      });
  auto spinFor = [&](double seconds) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::ok() && ros::WallTime::now() < end) {
      ros::spinOnce();
      ros::WallDuration(0.0002).sleep();
    }
  };
  // Nobody answers: the plant keeps stepping (zero-order hold of "no command" = throttle 0)
  // and every step after state 0 is a missed deadline.
  spinFor(1.5);
  ASSERT_TRUE(status);
  EXPECT_FALSE(status->lockstep);
  EXPECT_GT(status->step, 100u);
  EXPECT_EQ(status->deadlines_missed, status->step);
  EXPECT_EQ(status->commands_accepted, 0u);
  const hexa_msgs::PlantStatus before = *status;
  // Answering each state: most deadlines are met now (an answer arrives within a 5 ms step).
  answer = true;
  spinFor(1.5);
  const hexa_msgs::PlantStatus after = *status;
  const double steps = static_cast<double>(after.step - before.step);
  const double missed = static_cast<double>(after.deadlines_missed - before.deadlines_missed);
  EXPECT_GT(steps, 100.0);
  EXPECT_GT(after.commands_accepted, 0u);
  EXPECT_LT(missed / steps, 0.5) << missed << " of " << steps << " steps missed";
  RecordProperty("missed_fraction_with_answers", std::to_string(missed / steps));
  EXPECT_GT(last_state_step, after.step - 50);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_plant_bad_input");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
