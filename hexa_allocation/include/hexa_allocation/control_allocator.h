// Control allocation: wrench demand [thrust, tau_x, tau_y, tau_z] (N, N m, body FLU) -> rotor
// speeds (rad/s). Allocation is linear in omega^2 (lecture 11, section 4); speeds are limited to
// [speed_min, speed_max] of the motor model. Strategies follow PX4's control_allocator:
//   "pseudo_inverse"          omega^2 = B^+ w, then clipped to the limits (lecture eq. M^+).
//   "prioritized"             (default) exact priorities over the whole rotor space: roll/pitch
//                             (largest fraction along the demand), then thrust, then yaw, each
//                             optimal given the ones before, ties broken by the smallest rotor
//                             vector; a sequence of small LPs and a null-space QP (see README).
//   "sequential_desaturation" thrust and roll/pitch kept, yaw given up first, roll/pitch torque
//                             direction preserved when it has to be reduced (see README).
//   "wls"                     weighted least squares with bounds by an active set, like
//                             Paparazzi's wls_alloc (comparison).
//   "airmode"                 PX4 MC_AIRMODE-like desaturation along thrust (comparison).
// Pure Eigen; no ROS. Not thread-safe: one allocator per thread (the nodelet locks a mutex).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hexa_allocation/effectiveness.h"
#include "hexa_model/vehicle_params.h"

namespace hexa_allocation {

struct AllocationResult {
  Eigen::VectorXd
      rotor_speeds;  // rad/s, healthy rotors within [speed_min, speed_max]; failed rotors 0
  Eigen::Vector4d demanded = Eigen::Vector4d::Zero();  // N, N m (FLU), as passed to allocate()
  Eigen::Vector4d achieved =
      Eigen::Vector4d::Zero();  // N, N m (FLU), B(efficiency) * rotor_speeds^2
  std::array<bool, kNumAxes>
      axis_saturated{};  // demand on this axis not met (|achieved - demanded| > tolerance)
  std::array<bool, kNumAxes>
      axis_controllable{};            // axis can still be driven both ways around hover
  std::vector<bool> rotor_saturated;  // rotor at speed_min or speed_max (failed rotors: false)
  double condition_number = 0.0;      // of the axis-normalised B restricted to the kept axes
  // A demand component was NaN or infinite: it was allocated as 0 (the finite components as
  // given) and ControlAllocator::nonFiniteInputs() counted it.
  bool input_non_finite = false;
};

class ControlAllocator {
 public:
  // Throws std::invalid_argument when `params` fails VehicleParams::validate().
  explicit ControlAllocator(const hexa_model::VehicleParams& params);
  virtual ~ControlAllocator() = default;

  // Never throws. Finite output within the rotor limits for every input. A non-finite demand
  // component is allocated as 0 and flagged (input_non_finite, nonFiniteInputs()); a component
  // beyond 1000 x the wrench authority is allocated as 1000 x (roll and pitch scaled together,
  // so their direction is kept): nothing changes for any demand the nodelet accepts.
  AllocationResult allocate(const Eigen::Vector4d& demand) const;
  std::uint64_t nonFiniteInputs() const { return non_finite_inputs_; }

  // rotor_index is 0-based (paper rotor 1 = index 0); efficiency in [0, 1] scales the rotor's
  // column of B (0 = failed: commanded 0 rad/s and excluded). Recomputes the allocation from the
  // remaining rotors. Throws std::out_of_range / std::invalid_argument on bad arguments.
  void setRotorEfficiency(int rotor_index, double efficiency);
  const Eigen::VectorXd& rotorEfficiency() const { return efficiency_; }

  // Fraction in [0, 1] of the demanded yaw torque that is protected with roll/pitch priority
  // (0 = yaw entirely lowest priority, as PX4). Only the sequential strategy uses it.
  void setYawMargin(double yaw_margin);
  double yawMargin() const { return yaw_margin_; }

  virtual std::string strategy() const = 0;

  int numRotors() const { return static_cast<int>(efficiency_.size()); }
  const hexa_model::VehicleParams& params() const { return params_; }
  const EffectivenessMatrix& nominalEffectiveness() const { return b_nominal_; }
  EffectivenessMatrix effectiveness() const;  // with the efficiencies in force
  // Pseudo-inverse in physical units (omega^2 per unit wrench), n x 4; columns of dropped
  // (rank-deficient) axes are zero. B * allocationMatrix() = I on the kept axes.
  Eigen::MatrixXd allocationMatrix() const;
  const std::array<bool, kNumAxes>& axisControllable() const { return axis_controllable_; }
  const std::array<bool, kNumAxes>& axisKept() const { return axis_kept_; }
  double conditionNumber() const { return condition_number_; }

 protected:
  // Strategy hook: x = omega^2 / speed_max^2 of the healthy rotors (size healthy_.size()),
  // from the axis-normalised demand wn = axis_scale_^-1 * demand.
  virtual Eigen::VectorXd solve(const Eigen::Vector4d& wn) const = 0;

  void recompute();
  // Counts recompute() calls: strategies cache data derived from m_ and compare this first.
  std::uint64_t generation() const { return generation_; }

  hexa_model::VehicleParams params_;
  EffectivenessMatrix b_nominal_;  // physical units
  Eigen::VectorXd efficiency_;
  double yaw_margin_ = 0.0;

  // Internal, well-scaled problem over the healthy rotors only.
  std::vector<int> healthy_;                           // rotor indices with efficiency > 0
  Eigen::Vector4d axis_scale_;                         // wrench authority per axis (N, N m)
  Eigen::Matrix<double, kNumAxes, Eigen::Dynamic> m_;  // normalised B over healthy rotors
  Eigen::Matrix<double, Eigen::Dynamic, kNumAxes>
      p_;  // pseudo-inverse over kept axes (0 columns otherwise)
  Eigen::Matrix<double, Eigen::Dynamic, kNumAxes> p_controllable_;  // over controllable axes only
  Eigen::VectorXd x_min_, x_max_;                                   // (speed_min / speed_max)^2, 1
  std::array<bool, kNumAxes> axis_kept_{};          // survived the rank / conditioning guard
  std::array<bool, kNumAxes> axis_controllable_{};  // kept and reachable both ways around hover
  double condition_number_ = 0.0;

 private:
  std::uint64_t generation_ = 0;
  mutable std::uint64_t non_finite_inputs_ = 0;
};

// omega^2 = B^+ w, clipped. Axes that are not controllable are left out of the inverse.
class PseudoInverseAllocator : public ControlAllocator {
 public:
  using ControlAllocator::ControlAllocator;
  std::string strategy() const override { return "pseudo_inverse"; }

 protected:
  Eigen::VectorXd solve(const Eigen::Vector4d& wn) const override;
};

// PX4-like sequential desaturation (see README "Saturation semantics").
class SequentialDesaturationAllocator : public ControlAllocator {
 public:
  using ControlAllocator::ControlAllocator;
  std::string strategy() const override { return "sequential_desaturation"; }

 protected:
  Eigen::VectorXd solve(const Eigen::Vector4d& wn) const override;
};

// Exact priorities (see README "prioritized"): a lexicographic LP over the rotor box, then the
// smallest rotor vector among its optima. Holds per-call workspace: not thread-safe.
class PrioritizedAllocator : public ControlAllocator {
 public:
  explicit PrioritizedAllocator(const hexa_model::VehicleParams& params);
  ~PrioritizedAllocator() override;
  std::string strategy() const override { return "prioritized"; }

 protected:
  Eigen::VectorXd solve(const Eigen::Vector4d& wn) const override;

 private:
  struct Workspace;
  std::unique_ptr<Workspace> ws_;
};

// Paparazzi wls_alloc-like: min ||x - x_min||^2 + gamma ||W_v (M x - w)||^2 over the rotor box by
// a primal active set; W_v = (thrust 100, roll 1000, pitch 1000, yaw 1), gamma = 1e4.
class WlsAllocator : public ControlAllocator {
 public:
  explicit WlsAllocator(const hexa_model::VehicleParams& params);
  ~WlsAllocator() override;
  std::string strategy() const override { return "wls"; }

 protected:
  Eigen::VectorXd solve(const Eigen::Vector4d& wn) const override;

 private:
  struct Workspace;
  std::unique_ptr<Workspace> ws_;
};

// PX4 MC_AIRMODE = 1 (roll/pitch) like: roll/pitch mixed, thrust shifted up or down to fit them
// (what still does not fit is clipped); then yaw added and reduced to fit, with thrust lowered
// (never raised) to make room for it.
class AirmodeAllocator : public ControlAllocator {
 public:
  using ControlAllocator::ControlAllocator;
  std::string strategy() const override { return "airmode"; }

 protected:
  Eigen::VectorXd solve(const Eigen::Vector4d& wn) const override;
};

// The strategy named by allocatorStrategies(); throws std::invalid_argument otherwise.
std::unique_ptr<ControlAllocator> makeAllocator(const std::string& strategy,
                                                const hexa_model::VehicleParams& params);
std::vector<std::string> allocatorStrategies();  // the default, "prioritized", first
constexpr const char* kDefaultStrategy = "prioritized";

}  // namespace hexa_allocation
