// Library-only lockstep loop for scripts/benchmark_graph: the same chain as the nodelet graph
// (plant RK4 -> attitude DI -> altitude PID + rate DI -> allocation -> closed-loop motor PID ->
// plant), hovering in attitude mode, in one thread with no ROS messages at all. Mirrors the
// order of hexa_control's closed-loop harness (test/lib/closed_loop.h).
//
//   benchmark_library_loop <vehicle_file> [steps] [warmup]
// prints one JSON line: steps/s of the whole loop and the time from "state k available" to
// "motor command k computed" (controllers + allocation + motor controller), p50 / p99 in us.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <hexa_allocation/control_allocator.h>
#include <hexa_allocation/motor_controller.h>
#include <hexa_control/altitude_pid.h>
#include <hexa_control/attitude_di.h>
#include <hexa_control/rate_di.h>
#include <hexa_control/vehicle_model.h>
#include <hexa_model/multirotor_plant.h>
#include <hexa_model/vehicle_params_io.h>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s <vehicle_file> [steps] [warmup]\n", argv[0]);
    return 2;
  }
  const hexa_model::VehicleParams vehicle = hexa_model::loadVehicleParams(argv[1]);
  const long steps = argc > 2 ? std::atol(argv[2]) : 20000;
  const long warmup = argc > 3 ? std::atol(argv[3]) : 2000;
  const double dt = 0.001;

  hexa_model::PlantOptions po;
  po.dt = dt;
  hexa_model::MultirotorPlant plant(vehicle, po);
  hexa_model::PlantState init;
  init.position = Eigen::Vector3d(0.0, 0.0, 1.0);
  init.rotor_speeds =
      Eigen::VectorXd::Constant(vehicle.numRotors(), hexa_model::hoverRotorSpeed(vehicle));
  plant.reset(init);

  auto allocator = hexa_allocation::makeAllocator("pseudo_inverse", vehicle);
  hexa_allocation::MotorSpeedController motor(vehicle.motor, vehicle.numRotors(),
                                              hexa_allocation::MotorControlMode::kClosedLoopPid);
  hexa_control::AttitudeDi attitude{hexa_control::AttitudeDiGains()};
  hexa_control::RateDi rate(hexa_control::rateModelFromVehicle(vehicle),
                            hexa_control::RateDiGains());
  hexa_control::AltitudeGains ag;
  ag.thrust_max = std::min(ag.thrust_max, hexa_control::maxTotalThrust(vehicle));
  hexa_control::AltitudePid altitude(hexa_control::altitudeModelFromVehicle(vehicle), ag);
  altitude.initializeFromThrust(vehicle.mass * vehicle.gravity, 0.0, 0.0);

  using Clock = std::chrono::steady_clock;
  std::vector<double> compute_us;
  compute_us.reserve(static_cast<size_t>(std::max(0L, steps)));
  std::array<bool, 3> saturated{{false, false, false}};
  double previous_time = plant.state().time;
  Clock::time_point t_first;
  double checksum = 0.0;  // keeps the optimiser from dropping the loop
  for (long k = 0; k < warmup + steps; ++k) {
    if (k == warmup) t_first = Clock::now();
    const auto t0 = Clock::now();
    const hexa_model::PlantState& s = plant.state();
    const double step_dt = s.time - previous_time;
    previous_time = s.time;
    const Eigen::Vector3d euler = s.eulerZYX();

    hexa_control::AttitudeInput ai;
    ai.euler = euler;
    const Eigen::Vector3d rate_cmd = attitude.update(ai, step_dt).rate_cmd;
    hexa_control::AltitudeInput alt_in;
    alt_in.altitude_cmd = 1.0;
    alt_in.altitude = s.position.z();
    alt_in.vertical_velocity = s.velocity.z();
    alt_in.roll = euler(0);
    alt_in.pitch = euler(1);
    const hexa_control::AltitudeOutput alt = altitude.update(alt_in, step_dt);
    hexa_control::RateInput ri;
    ri.rate_cmd = rate_cmd;
    ri.rate = s.angular_velocity;
    ri.rotor_speeds = s.rotor_speeds;
    ri.axis_saturated = saturated;
    const hexa_control::RateOutput ro = rate.update(ri, step_dt);
    const hexa_allocation::AllocationResult ar =
        allocator->allocate(Eigen::Vector4d(alt.thrust, ro.torque(0), ro.torque(1), ro.torque(2)));
    saturated = {{ar.axis_saturated[hexa_allocation::kRoll],
                  ar.axis_saturated[hexa_allocation::kPitch],
                  ar.axis_saturated[hexa_allocation::kYaw]}};
    const Eigen::VectorXd throttle = motor.throttle(ar.rotor_speeds, s.rotor_speeds, dt);
    const auto t1 = Clock::now();
    if (k >= warmup)
      compute_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    checksum += throttle.sum();
    plant.setThrottle(throttle);
    plant.step();
  }
  const double span = std::chrono::duration<double>(Clock::now() - t_first).count();
  std::sort(compute_us.begin(), compute_us.end());
  auto pct = [&](double p) {
    if (compute_us.empty()) return 0.0;
    return compute_us[std::min(compute_us.size() - 1,
                               static_cast<size_t>(p / 100.0 * (compute_us.size() - 1) + 0.5))];
  };
  std::printf(
      "{\"steps_per_s\": %.1f, \"latency_p50_us\": %.2f, \"latency_p99_us\": %.2f, "
      "\"samples\": %zu, \"final_altitude\": %.4f, \"checksum\": %.6g}\n",
      span > 0 ? steps / span : 0.0, pct(50), pct(99), compute_us.size(),
      plant.state().position.z(), checksum);
  return 0;
}
