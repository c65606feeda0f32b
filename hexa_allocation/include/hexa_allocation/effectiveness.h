// Rotor geometry -> control effectiveness matrix B (PX4's ActuatorEffectivenessRotors idea):
// wrench = B * omega^2, wrench = [thrust (N), tau_x, tau_y, tau_z (N m)] in body FLU (REP-103).
// Pure Eigen; no ROS.
#pragma once

#include <string>

#include <Eigen/Core>

#include "hexa_model/vehicle_params.h"

namespace hexa_allocation {

// Wrench component order used everywhere in this package (= hexa_msgs/AllocationStatus AXIS_*).
enum Axis : int { kThrust = 0, kRoll = 1, kPitch = 2, kYaw = 3 };
constexpr int kNumAxes = 4;

using EffectivenessMatrix = Eigen::Matrix<double, kNumAxes, Eigen::Dynamic>;

// Column i (rotor i+1, paper numbering) for a hub at r_i = arm (cos a, sin a, 0) (FLU):
//   thrust  c_T
//   torque  r_i x (0, 0, c_T)  = c_T (r_y, -r_x, 0)
//   yaw     -spinSign_i * c_Q  (reaction drag torque opposes the rotor's spin: a clockwise rotor
//                               pushes the body counter-clockwise, +tau_z)
// For hexa_x_paper this is the paper's eq. (5): roll and yaw rows as printed, pitch row = -tau_y.
EffectivenessMatrix effectivenessMatrix(const hexa_model::VehicleParams& params);

// Same with column i scaled by efficiency(i) in [0, 1] (weakened or failed rotors).
EffectivenessMatrix effectivenessMatrix(const hexa_model::VehicleParams& params,
                                        const Eigen::VectorXd& efficiency);

// Largest |component| of each wrench axis the healthy vehicle can produce (all rotors that push
// the axis one way at speed_max, the others at 0): thrust, |tau_x|, |tau_y|, |tau_z|.
// Used to define "absurd" demands (see README) and for axis scaling.
Eigen::Vector4d wrenchAuthority(const hexa_model::VehicleParams& params);

// A demand beyond this multiple of the vehicle's wrench authority is not a saturating controller
// any more but a fault (unit error, overflow). Not 10: yaw authority is only the c_Q drag torque
// (1.49 N m on hexa_x_paper) while the DI rate loop asks J_zz K_p = 14.6 N m per rad/s of
// yaw-rate error (up to its 2 rad/s rate_limit and beyond while tumbling), so a plain 10 deg yaw
// step (20 N m) is a legitimate saturating demand.
constexpr double kAbsurdDemandFactor = 1000.0;

// Why the Allocation refuses a demand (thrust, tau_x, tau_y, tau_z): a non-finite value, or an
// axis beyond kAbsurdDemandFactor x `authority` (wrenchAuthority). Empty when it is acceptable.
std::string checkWrenchDemand(const Eigen::Vector4d& demand, const Eigen::Vector4d& authority);

// --- Lecture 11 (Quan Quan) frame conversion --------------------------------------------------
// The lecture writes the wrench in FRD body axes (x forward, y right, z down) with thrust as a
// positive magnitude along -z. Converting FLU <-> FRD keeps thrust and tau_x and negates tau_y
// and tau_z; the matrix is its own inverse: w_frd = S w_flu, w_flu = S w_frd.
Eigen::Matrix4d fluFrdWrenchSwap();

// The lecture's rotor azimuths are measured clockwise from the nose seen from above (FRD);
// REP-103/hexa angles are counter-clockwise (FLU): angle_flu = -azimuth_clockwise.
double fluAngleFromClockwiseAzimuth(double azimuth_clockwise);

// The lecture's M_n (rows f, tau_x, tau_y, tau_z in FRD, columns in the same rotor order as
// `b_flu`): M = S * B_flu. B_flu = S * M for the inverse direction.
EffectivenessMatrix toFrd(const EffectivenessMatrix& b_flu);
EffectivenessMatrix fromFrd(const EffectivenessMatrix& m_frd);

}  // namespace hexa_allocation
