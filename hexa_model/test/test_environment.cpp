// The environment models (issue 13 item 1): the seeded source, Dryden turbulence against its
// specified intensities and correlation, wind through the drag, the battery, the sensor model
// and the environment file reader.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "hexa_model/environment_io.h"
#include "hexa_model/multirotor_plant.h"
#include "hexa_model/random_source.h"
#include "hexa_model/rotation.h"
#include "hexa_model/sensor_model.h"
#include "hexa_model/vehicle_params_io.h"
#include "hexa_model/wind.h"

using namespace hexa_model;

namespace {

VehicleParams airframe(const std::string& name) {
  return loadVehicleParams(std::string(HEXA_CONFIG_DIR) + "/" + name + ".yaml");
}

struct Stats {
  double mean = 0.0, sd = 0.0;
};
Stats stats(const std::vector<double>& x) {
  Stats s;
  for (double v : x) s.mean += v;
  s.mean /= static_cast<double>(x.size());
  for (double v : x) s.sd += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(s.sd / static_cast<double>(x.size() - 1));
  return s;
}
// Normalised autocorrelation at `lag` samples.
double autocorrelation(const std::vector<double>& x, std::size_t lag) {
  const Stats s = stats(x);
  double sum = 0.0;
  for (std::size_t i = 0; i + lag < x.size(); ++i) sum += (x[i] - s.mean) * (x[i + lag] - s.mean);
  return sum / static_cast<double>(x.size() - lag) / (s.sd * s.sd);
}

}  // namespace

TEST(RandomSource, SeededDeterministicAndStandardNormal) {
  RandomSource a(7), b(7), c(8);
  std::vector<double> x;
  bool differs = false;
  for (int i = 0; i < 200000; ++i) {
    const double v = a.normal();
    ASSERT_EQ(v, b.normal());  // bit for bit
    differs = differs || v != c.normal();
    x.push_back(v);
  }
  EXPECT_TRUE(differs);
  const Stats s = stats(x);
  // 200000 samples: standard errors 0.0022 (mean) and 0.0016 (sd); bounds at ~4.5 of them.
  EXPECT_NEAR(s.mean, 0.0, 0.01);
  EXPECT_NEAR(s.sd, 1.0, 0.007);
  RandomSource first(0);
  EXPECT_NE(first.next(), first.next());  // seed 0 is a seed like any other
}

TEST(DrydenWind, LowAltitudeScalesOfTheHandbook) {
  // h = 10 ft (the model's floor): base = 0.177 + 0.00823 = 0.18523.
  const DrydenScales s = drydenLowAltitude(1.0, 10.0);
  EXPECT_DOUBLE_EQ(s.sigma_w, 1.0);
  EXPECT_NEAR(s.sigma_u, 1.0 / std::pow(0.18523, 0.4), 1e-12);
  EXPECT_NEAR(s.length_w, 3.048, 1e-12);
  EXPECT_NEAR(s.length_u, 10.0 / std::pow(0.18523, 1.2) * 0.3048, 1e-12);
  // At 1000 ft and above: L_u = L_w = 1000 ft, sigma_u = sigma_w (base = 1).
  const DrydenScales high = drydenLowAltitude(1000.0, 10.0);
  EXPECT_NEAR(high.length_u, 304.8, 1e-9);
  EXPECT_NEAR(high.sigma_u, high.sigma_w, 1e-12);
}

TEST(DrydenWind, IntensityAndCorrelationTimeMatchTheSpectra) {
  WindParams p;
  p.mean = Eigen::Vector3d(0.0, 8.0, 0.0);  // along +y: u is world y, v is world -x
  p.turbulence_w20 = 8.0;
  p.seed = 3;
  DrydenWind wind(p);
  const double dt = 0.001, z = 2.0;
  const DrydenScales s = drydenLowAltitude(z, 8.0);
  std::vector<double> u, v, w;
  const int n = 2000000;  // 2000 s: ~700 correlation times of u, ~5000 of w
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& x = wind.update(dt, z, Eigen::Vector3d::Zero());
    u.push_back(x.y());
    v.push_back(-x.x());
    w.push_back(x.z());
  }
  const Stats su = stats(u), sv = stats(v), sw = stats(w);
  std::printf("sigma u %.4f (%.4f), v %.4f (%.4f), w %.4f (%.4f); mean u %.4f\n", su.sd, s.sigma_u,
              sv.sd, s.sigma_v, sw.sd, s.sigma_w, su.mean);
  // Measured with seed 3: u +6.7 %, v -2.1 %, w -0.3 % off the specified sigma, as expected from
  // the spread of ~350 (u) and ~2600 (v, w) independent variance samples (sd 3.8 %, 1.4 %).
  EXPECT_NEAR(su.mean, 8.0, 0.15 * s.sigma_u);
  EXPECT_NEAR(su.sd / s.sigma_u, 1.0, 0.08);
  EXPECT_NEAR(sv.sd / s.sigma_v, 1.0, 0.06);
  EXPECT_NEAR(sw.sd / s.sigma_w, 1.0, 0.06);
  // u: exponential autocorrelation, e^-1 at lag L_u / V.
  const std::size_t lag_u = static_cast<std::size_t>(s.length_u / 8.0 / dt);
  EXPECT_NEAR(autocorrelation(u, lag_u), std::exp(-1.0), 0.06);
  // w: R(xi) = sigma^2 e^(-xi/L) (1 - xi/(2L)): 0 at xi = 2 L_w, e^-1/2 at L_w.
  const std::size_t lag_w = static_cast<std::size_t>(s.length_w / 8.0 / dt);
  EXPECT_NEAR(autocorrelation(w, lag_w), 0.5 * std::exp(-1.0), 0.04);
  EXPECT_NEAR(autocorrelation(w, 2 * lag_w), 0.0, 0.04);

  // The same seed: the same wind, bit for bit; no turbulence: the mean exactly.
  DrydenWind again(p);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(again.update(dt, z, Eigen::Vector3d::Zero()).y(), u[i]);
  p.turbulence_w20 = 0.0;
  DrydenWind calm(p);
  EXPECT_EQ(calm.update(dt, z, Eigen::Vector3d::Zero()), p.mean);
}

TEST(PlantEnvironment, ConstantWindActsThroughTheLinearDrag) {
  for (const char* name : {"hexa_x_paper", "hexa_plus_lecture", "quad_x"}) {
    const VehicleParams params = airframe(name);
    PlantOptions windy;
    windy.wind.mean = Eigen::Vector3d(6.0, -3.0, 0.5);
    MultirotorPlant still(params), blown(params, windy);
    PlantState s;
    s.position = Eigen::Vector3d(0.0, 0.0, 5.0);
    s.velocity = Eigen::Vector3d(1.0, 0.5, -0.2);
    s.orientation = quaternionFromEulerZYX({0.2, -0.1, 0.7});
    s.rotor_speeds = Eigen::VectorXd::Constant(params.numRotors(), hoverRotorSpeed(params));
    still.reset(s);
    blown.reset(s);
    // F = -K_lin (v_b - R^T w): the difference is R K_lin R^T w / m.
    const Eigen::Matrix3d R = s.orientation.toRotationMatrix();
    const Eigen::Vector3d expected =
        R * params.linear_drag.cwiseProduct(R.transpose() * windy.wind.mean) / params.mass;
    const Eigen::Vector3d got = blown.accelerationWorld() - still.accelerationWorld();
    EXPECT_LT((got - expected).norm(), 1e-12) << name;
    EXPECT_EQ(blown.wind(), windy.wind.mean);
  }
  PlantOptions no_drag;
  no_drag.drag = false;
  no_drag.wind.mean = Eigen::Vector3d(1.0, 0.0, 0.0);
  EXPECT_THROW(MultirotorPlant(airframe("quad_x"), no_drag), std::invalid_argument);
  PlantOptions storm;
  storm.wind.mean = Eigen::Vector3d(80.0, 0.0, 0.0);
  EXPECT_THROW(MultirotorPlant(airframe("quad_x"), storm), std::invalid_argument);
}

TEST(PlantEnvironment, BatteryDrainScalesTheMotorSpeeds) {
  const VehicleParams params = airframe("hexa_x_paper");
  PlantOptions drain;
  drain.ideal_motors = true;
  drain.battery.drain_rate = 0.05;
  PlantOptions nominal;
  nominal.ideal_motors = true;
  MultirotorPlant a(params, drain), b(params, nominal);
  PlantState s;
  s.position = Eigen::Vector3d(0.0, 0.0, 100.0);
  a.reset(s);
  b.reset(s);
  const Eigen::VectorXd throttle = Eigen::VectorXd::Constant(params.numRotors(), 0.6);
  a.setThrottle(throttle);
  b.setThrottle(throttle);
  for (int i = 0; i < 2001; ++i) {
    a.step();
    b.step();
  }
  // The last step started at t = 2.0 s: supply 1 - 0.05 * 2 = 0.9.
  EXPECT_NEAR(a.supply(), 0.9, 1e-12);
  EXPECT_NEAR(a.state().rotor_speeds[0] / b.state().rotor_speeds[0], 0.9, 1e-12);
  EXPECT_EQ(b.supply(), 1.0);
}

TEST(SensorModel, DelayHoldNoiseAndBias) {
  const VehicleParams params = airframe("quad_x");
  MultirotorPlant plant(params);
  PlantState s;
  s.position = Eigen::Vector3d(0.0, 0.0, 50.0);  // falling: every step's truth differs
  plant.reset(s);
  const double dt = plant.options().dt;

  SensorParams delay;
  delay.delay_steps = 3;
  delay.estimate_rate = 250.0;  // a new estimate every 4 steps
  SensorModel delayed(delay, dt);
  std::vector<StateMeasurement> truth;
  for (int k = 0; k < 40; ++k) {
    truth.push_back(trueMeasurement(plant, true));
    const StateMeasurement m = delayed.measure(truth.back());
    EXPECT_EQ(m.step, truth.back().step);
    const int sampled = k - k % 4;  // the last estimate's step
    const int source = std::max(0, sampled - 3);
    EXPECT_EQ(m.position, truth[source].position) << k;
    EXPECT_EQ(m.velocity, truth[source].velocity) << k;
    EXPECT_EQ(m.rotor_speeds, truth.back().rotor_speeds);  // passes through, now
    EXPECT_EQ(&delayed.measure(truth.back()), &delayed.measure(truth.back()));  // republish
    plant.step();
  }

  SensorParams noisy;
  noisy.gyro_noise = 0.01;
  noisy.gyro_bias = 0.02;
  noisy.position_noise = 0.05;
  noisy.attitude_noise = 0.003;
  noisy.seed = 11;
  SensorModel sensor(noisy, dt), same(noisy, dt);
  const Eigen::Vector3d bias = sensor.gyroBias();
  EXPECT_GT(bias.norm(), 0.0);
  std::vector<double> p, x, roll;
  StateMeasurement t = trueMeasurement(plant, true);
  for (int k = 0; k < 50000; ++k) {
    t.step = 100 + k;
    const StateMeasurement& m = sensor.measure(t);
    EXPECT_EQ(m.angular_velocity, same.measure(t).angular_velocity);
    p.push_back(m.angular_velocity.x() - t.angular_velocity.x());
    x.push_back(m.position.x() - t.position.x());
    roll.push_back(m.euler.x() - t.euler.x());
  }
  EXPECT_EQ(sensor.gyroBias(), bias);  // no walk: constant
  // 50000 samples: sd within 1.5 %, the mean is the bias.
  EXPECT_NEAR(stats(p).mean, bias.x(), 4.0 * 0.01 / std::sqrt(50000.0));
  EXPECT_NEAR(stats(p).sd, 0.01, 0.00015);
  EXPECT_NEAR(stats(x).sd, 0.05, 0.00075);
  EXPECT_NEAR(stats(roll).sd, 0.003, 0.00006);

  SensorParams walk;
  walk.gyro_bias_walk = 0.01;  // rad/s/sqrt(s): after 10 s, sd 0.0316 rad/s over seeds
  std::vector<double> end;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    walk.seed = seed;
    SensorModel w(walk, dt);
    for (int k = 0; k < 10000; ++k) {
      t.step = k;
      w.measure(t);
    }
    end.push_back(w.gyroBias().y());
  }
  // 200 walks: the sd of the end point within 15 % (its standard error is 5 %).
  EXPECT_NEAR(stats(end).sd, 0.01 * std::sqrt(10.0), 0.15 * 0.01 * std::sqrt(10.0));
}

TEST(EnvironmentFile, ReadsEveryKeyAndRefusesBadOnesWithLineAndReason) {
  const EnvironmentParams e = parseEnvironment(
      "description: gusty\n"
      "wind: {mean: [3, 4, 0], turbulence_w20: 5.0, seed: 9}\n"
      "battery: {drain_rate: 0.001}\n"
      "sensors:\n"
      "  gyro_noise: 0.01\n  gyro_bias: 0.002\n  gyro_bias_walk: 0.0001\n"
      "  attitude_noise: 0.001\n  position_noise: 0.02\n  velocity_noise: 0.03\n"
      "  acceleration_noise: 0.1\n  delay_steps: 2\n  estimate_rate: 250\n  seed: 4\n",
      "e.yaml", 1000.0);
  EXPECT_EQ(e.wind.mean, Eigen::Vector3d(3, 4, 0));
  EXPECT_EQ(e.wind.turbulence_w20, 5.0);
  EXPECT_EQ(e.wind.seed, 9u);
  EXPECT_EQ(e.battery.drain_rate, 0.001);
  EXPECT_EQ(e.sensors.delay_steps, 2);
  EXPECT_EQ(e.sensors.estimate_rate, 250.0);
  EXPECT_EQ(e.sensors.seed, 4u);
  EXPECT_TRUE(e.active());
  EXPECT_NE(e.describe().find("wind 5.00 m/s"), std::string::npos) << e.describe();
  EXPECT_FALSE(parseEnvironment("", "empty.yaml", 1000.0).active());

  auto refused = [](const std::string& text, const std::string& expected) {
    try {
      parseEnvironment(text, "bad.yaml", 1000.0);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  refused("wind:\n  speed: 3\n", "bad.yaml:2: environment key 'wind/speed' is unknown");
  refused("gusts: 1\n", "'gusts' is unknown (known: battery, description, sensors, wind)");
  refused("sensors: {gyro_noise: -0.1}\n", "'sensors/gyro_noise' must be in [0, 1]");
  refused("sensors: {gyro_noise: .nan}\n", "must be a finite number");
  refused("sensors: {delay_steps: 2.5}\n", "'sensors/delay_steps' must be an integer");
  refused("sensors: {estimate_rate: 5000}\n", "the plant rate");
  refused("wind: {mean: [1, 2]}\n", "'wind/mean' must be a list of 3 numbers");
  refused("wind: {turbulence_w20: true}\n", "must be a finite number");
  refused("battery: {drain_rate: 2}\n", "'battery/drain_rate' must be in [0, 0.1]");
  refused("wind: [1, 2\n", "not valid YAML");
  EXPECT_THROW(loadEnvironment("/nonexistent/e.yaml", 1000.0), std::runtime_error);
}
