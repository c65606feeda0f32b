// Rotation-matrix helpers for position and attitude control (lecture 11, section 2 "desired
// rotation matrix" and section 3). Pure Eigen.
//
// Frames. hexa uses REP-103: world ENU (z up), body FLU (thrust along +body z); R maps body
// vectors to world vectors, R = Rz(yaw) Ry(pitch) Rx(roll) (ZYX). The lecture works in NED/FRD
// (z down, thrust along -body z). The two are related by the constant rotations
//   T = nedFromEnu() = [0 1 0; 1 0 0; 0 0 -1]   (world: x_N = y_E, y_N = x_E, z_N = -z_E)
//   F = frdFromFlu() = diag(1, -1, -1)          (body:  x_F = x_F, y_R = -y_L, z_D = -z_U)
// so R_ned = T R_enu F, and the ZYX angles convert as roll_ned = roll_enu,
// pitch_ned = -pitch_enu (FLU positive pitch is nose DOWN), yaw_ned = pi/2 - yaw_enu.
//
// Thrust direction. Lecture (NED): g e3 - (f/m) r3 = a_d  =>  r3_ned = (g e3 - a_d)/||.||.
// ENU: the thrust acts along +r3 and gravity along -e3, so (f/m) r3 - g e3 = a_d  =>
//   r3_enu = (a_d + g e3) / ||a_d + g e3||,   f_d = m r3^T (a_d + g e3).
// Both describe the same physical vector: r3_ned = -T r3_enu, since the FRD body z axis is
// minus the FLU one.
//
// Large-angle construction. Because R = Rz Ry Rx in both conventions, r3 = R e3 has the same
// algebraic form in ENU/FLU as the lecture's (*):
//   r3 = [cos(psi) sin(theta) cos(phi) + sin(psi) sin(phi);
//         sin(psi) sin(theta) cos(phi) - cos(psi) sin(phi);
//         cos(phi) cos(theta)]                               = [a11; a12; a13]
// and the lecture's two solutions carry over (with ENU r3 and ENU yaw):
//   theta_0 = atan2( cos(psi) a11 + sin(psi) a12,  a13),  phi_0 = asin(sin(psi) a11 - cos(psi) a12)
//   theta_1 = atan2(-cos(psi) a11 - sin(psi) a12, -a13),  phi_1 = sign(phi_0) pi - phi_0
// DEPARTURE: the lecture prints phi_1 = phi_0 - sign(phi_0) pi. Since sin(phi) = sin(psi) a11 -
// cos(psi) a12 exactly, the second root of that equation is pi - phi_0 (mod 2 pi); the printed
// value has sin(phi_1) = -sin(phi_0) and does not solve (*) (the unit test shows it). theta_1
// as printed is right for phi_1 = sign(phi_0) pi - phi_0 (cos(phi_1) = -cos(phi_0)).
// Branches pair as (phi_0, theta_0) and (phi_1, theta_1): each pair solves (*) exactly (the
// mixed pairs do not), and the two attitudes differ by a half turn about the thrust axis,
// R_1 = R_0 Rz(pi). So (*) alone cannot pick the branch: r3 fixes only 2 DOF. We choose with
// the body x axis r1 = [cos(theta) cos(psi); cos(theta) sin(psi); -sin(theta)]: its projection
// on the desired heading [cos(psi); sin(psi); 0] is cos(theta), so the branch with
// cos(theta) >= 0 is the one whose nose points along psi_d (for any thrust direction above the
// horizon, a13 > 0, this is branch 0 with |phi|, |theta| < 90 deg). The other branch would make
// the vehicle fly "backwards and upside-down" with yaw psi_d + pi in effect. Alternatively
// (selectClosestBranch) the branch closest to a reference attitude (e.g. the current one) is
// chosen, which keeps the command continuous through inverted flight.
// sign(0) is taken as +1 (phi_0 = 0 gives phi_1 = pi).
#pragma once

#include <Eigen/Core>

namespace hexa_control {

// [x]_x: hat(a) b = a x b.
Eigen::Matrix3d hat(const Eigen::Vector3d& v);
// Inverse of hat on the skew-symmetric part: vee(hat(v)) = v (the lecture's "vex").
Eigen::Vector3d vee(const Eigen::Matrix3d& m);

// R = Rz(yaw) Ry(pitch) Rx(roll) (body -> world). rpy = (roll, pitch, yaw).
Eigen::Matrix3d rotationFromEulerZYX(const Eigen::Vector3d& rpy);
// Its inverse is hexa_model::eulerZYXFromRotation (hexa_model/rotation.h), the one extraction.

// Frame conversion (see the header comment).
Eigen::Matrix3d nedFromEnu();  // T, also enuFromNed (T = T^T = T^-1)
Eigen::Matrix3d frdFromFlu();  // F, also fluFromFrd
// R_ned = T R_enu F, and back (the same formula).
Eigen::Matrix3d rotationNedFromEnu(const Eigen::Matrix3d& r_enu);
Eigen::Matrix3d rotationEnuFromNed(const Eigen::Matrix3d& r_ned);

// Unit thrust direction r3_d = (a_d + g e3)/||a_d + g e3|| in ENU (gravity > 0 is the magnitude).
// If ||a_d + g e3|| is (nearly) zero -- free fall demanded -- or a_d is not finite, returns e3
// (level) and sets *degenerate (if given) to true.
Eigen::Vector3d thrustDirectionEnu(const Eigen::Vector3d& accel_d, double gravity,
                                   bool* degenerate = nullptr);

// Lecture small-angle construction (valid in ENU/FLU with ENU yaw as printed):
//   r1_bar = [cos(psi); sin(psi); 0], r2 = r3 x r1_bar / ||.||, R_d = [r2 x r3, r2, r3].
// Orthonormal for every r3 not parallel to r1_bar; if it is (thrust horizontal along the
// heading), r2 is taken from the heading's left direction [-sin(psi); cos(psi); 0] instead.
Eigen::Matrix3d desiredRotationSmallAngle(const Eigen::Vector3d& r3_d, double yaw_d);

struct EulerSolution {
  double roll = 0.0;                                       // rad, phi_d
  double pitch = 0.0;                                      // rad, theta_d
  double yaw = 0.0;                                        // rad, psi_d (input, wrapped)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // Rz Ry Rx of the three angles
};

struct EulerBranches {
  EulerSolution branch[2];  // [0]: (phi_0, theta_0), [1]: (phi_1, theta_1) of the lecture
};

// Both large-angle solutions of (*) for a unit r3_d (normalised here) and yaw psi_d.
EulerBranches desiredEulerLargeAngle(const Eigen::Vector3d& r3_d, double yaw_d);

// Index of the branch whose body x axis points along the desired heading (cos(theta) >= 0;
// ties -> branch 0). See the header comment.
int selectHeadingBranch(const EulerBranches& branches);
// Index of the branch with the smallest rotation angle to `reference` (max trace(ref^T R)).
int selectClosestBranch(const EulerBranches& branches, const Eigen::Matrix3d& reference);

// Geodesic angle between two rotations, rad in [0, pi].
double rotationAngleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

}  // namespace hexa_control
