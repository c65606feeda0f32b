// Desired rotation matrix from the thrust direction (lecture 11 section 2), the ENU <-> NED
// conversion, and the Euler branch choice.
#include <cmath>

#include <hexa_model/rotation.h>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "hexa_control/rotation_matrix.h"

using namespace hexa_control;

namespace {

constexpr double kDeg = M_PI / 180.0;

double maxAbs(const Eigen::Matrix3d& m) { return m.cwiseAbs().maxCoeff(); }

Eigen::Matrix3d rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix(); }
Eigen::Matrix3d ry(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).matrix(); }
Eigen::Matrix3d rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix(); }

// Angles whose tilt acos(cos(phi) cos(theta)) is at most `max_tilt`, |phi|, |theta| < 90 deg.
struct AttitudeSampler {
  std::mt19937 rng{12345};
  std::uniform_real_distribution<double> u{-1.0, 1.0};
  Eigen::Vector3d next(double max_tilt) {
    for (;;) {
      const Eigen::Vector3d rpy(u(rng) * max_tilt, u(rng) * max_tilt, u(rng) * M_PI);
      if (std::acos(std::cos(rpy.x()) * std::cos(rpy.y())) <= max_tilt) return rpy;
    }
  }
};

}  // namespace

TEST(RotationMatrix, HatVeeAndEuler) {
  const Eigen::Vector3d a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  EXPECT_LT((hat(a) * b - a.cross(b)).norm(), 1e-15);
  EXPECT_LT((vee(hat(a)) - a).norm(), 1e-15);
  const Eigen::Vector3d rpy(0.2, -0.4, 2.5);
  const Eigen::Matrix3d r = rotationFromEulerZYX(rpy);
  EXPECT_LT(maxAbs(r - rz(rpy.z()) * ry(rpy.y()) * rx(rpy.x())), 1e-15);
  EXPECT_LT((hexa_model::eulerZYXFromRotation(r) - rpy).norm(), 1e-12);
}

TEST(RotationMatrix, NedEnuConversionOfEulerAngles) {
  // R_ned = T R_enu F: roll kept, pitch negated (FLU pitch > 0 is nose down), yaw -> pi/2 - yaw.
  const Eigen::Vector3d rpy_enu(0.3, 0.2, 0.7);
  const Eigen::Matrix3d r_ned = rotationNedFromEnu(rotationFromEulerZYX(rpy_enu));
  const Eigen::Vector3d rpy_ned = hexa_model::eulerZYXFromRotation(r_ned);
  EXPECT_NEAR(rpy_ned.x(), rpy_enu.x(), 1e-12);
  EXPECT_NEAR(rpy_ned.y(), -rpy_enu.y(), 1e-12);
  EXPECT_NEAR(rpy_ned.z(), M_PI / 2 - rpy_enu.z(), 1e-12);
  EXPECT_LT(maxAbs(rotationEnuFromNed(r_ned) - rotationFromEulerZYX(rpy_enu)), 1e-15);
  // A level vehicle heading north: ENU yaw 90 deg, NED yaw 0.
  EXPECT_LT(maxAbs(rotationNedFromEnu(rz(M_PI / 2)) - Eigen::Matrix3d::Identity()), 1e-15);
}

TEST(RotationMatrix, ThrustDirectionEnuMatchesLectureNed) {
  // Lecture: r3_ned = (g e3 - a_ned)/||.||; ENU: r3_enu = (a + g e3)/||.||; r3_ned = -T r3_enu.
  const double g = 9.81;
  const Eigen::Vector3d a_enu(2.0, -1.0, 0.5);
  const Eigen::Vector3d a_ned = nedFromEnu() * a_enu;
  const Eigen::Vector3d r3_ned = (g * Eigen::Vector3d::UnitZ() - a_ned).normalized();
  const Eigen::Vector3d r3_enu = thrustDirectionEnu(a_enu, g);
  EXPECT_LT((r3_ned + nedFromEnu() * r3_enu).norm(), 1e-15);
  bool degenerate = false;
  EXPECT_EQ(thrustDirectionEnu(Eigen::Vector3d(0, 0, -g), g, &degenerate),
            Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(degenerate);
  EXPECT_EQ(thrustDirectionEnu(Eigen::Vector3d(NAN, 0, 0), g, &degenerate),
            Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(degenerate);
}

TEST(RotationMatrix, LargeAngleBothBranchesUpTo60Deg) {
  AttitudeSampler sampler;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d rpy = sampler.next(60.0 * kDeg);
    const Eigen::Matrix3d r_true = rotationFromEulerZYX(rpy);
    const Eigen::Vector3d r3 = r_true.col(2);
    const EulerBranches b = desiredEulerLargeAngle(r3, rpy.z());
    // Branch 0 recovers the Euler angles (|phi|, |theta| < 90 deg) and the rotation.
    EXPECT_NEAR(b.branch[0].roll, rpy.x(), 1e-9);
    EXPECT_NEAR(b.branch[0].pitch, rpy.y(), 1e-9);
    EXPECT_LT(maxAbs(b.branch[0].rotation - r_true), 1e-9);
    // Branch 1 also solves (*) exactly (same thrust axis), rotated half a turn about it.
    EXPECT_LT((b.branch[1].rotation.col(2) - r3).norm(), 1e-9);
    EXPECT_LT(maxAbs(b.branch[1].rotation - r_true * rz(M_PI)), 1e-9);
    EXPECT_GT(std::abs(b.branch[1].roll), M_PI / 2 - 1e-9);
    // The heading rule picks branch 0: the nose points along psi_d.
    EXPECT_EQ(selectHeadingBranch(b), 0);
    EXPECT_EQ(selectClosestBranch(b, r_true), 0);
  }
}

TEST(RotationMatrix, BranchOneRecoversItsOwnEulerAngles) {
  // True attitude written with |phi| > 90 deg and |theta| > 90 deg (tilt <= 60 deg):
  // (*) returns it as branch 1, and the closest-branch rule recovers exactly this attitude.
  AttitudeSampler sampler;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d base = sampler.next(60.0 * kDeg);
    const double phi = base.x() >= 0.0 ? M_PI - base.x() : -M_PI - base.x();
    const double theta = base.y() >= 0.0 ? base.y() - M_PI : base.y() + M_PI;
    const Eigen::Vector3d rpy(phi, theta, base.z());
    const Eigen::Matrix3d r_true = rotationFromEulerZYX(rpy);
    const EulerBranches b = desiredEulerLargeAngle(r_true.col(2), rpy.z());
    EXPECT_NEAR(b.branch[1].roll, phi, 1e-9);
    EXPECT_NEAR(b.branch[1].pitch, theta, 1e-9);
    EXPECT_LT(maxAbs(b.branch[1].rotation - r_true), 1e-9);
    EXPECT_EQ(selectClosestBranch(b, r_true), 1);
    // ... while the heading rule prefers the equivalent upright representation (branch 0).
    EXPECT_EQ(selectHeadingBranch(b), 0);
  }
}

TEST(RotationMatrix, PrintedPhi1DoesNotSolveTheEquation) {
  // The lecture prints phi_1 = phi_0 - sign(phi_0) pi. Its sine is -sin(phi_0), so together
  // with theta_1 it does not reproduce r3; the implemented sign(phi_0) pi - phi_0 does.
  const Eigen::Vector3d rpy(25.0 * kDeg, -20.0 * kDeg, 40.0 * kDeg);
  const Eigen::Vector3d r3 = rotationFromEulerZYX(rpy).col(2);
  const EulerBranches b = desiredEulerLargeAngle(r3, rpy.z());
  const double phi1_printed = b.branch[0].roll - M_PI;
  const Eigen::Vector3d r3_printed =
      rotationFromEulerZYX(Eigen::Vector3d(phi1_printed, b.branch[1].pitch, rpy.z())).col(2);
  EXPECT_GT((r3_printed - r3).norm(), 0.5);
  EXPECT_LT((b.branch[1].rotation.col(2) - r3).norm(), 1e-12);
}

TEST(RotationMatrix, InvertedThrustHeadingRulePicksNoseAlongHeading) {
  // Thrust axis below the horizon (a13 < 0): branch 0 has |theta| > 90 deg, branch 1 keeps the
  // nose along psi_d (cos(theta) > 0), and the heading rule picks it.
  const Eigen::Vector3d r3 = Eigen::Vector3d(0.3, 0.2, -0.9).normalized();
  const double yaw = 0.4;
  const EulerBranches b = desiredEulerLargeAngle(r3, yaw);
  for (int k = 0; k < 2; ++k) EXPECT_LT((b.branch[k].rotation.col(2) - r3).norm(), 1e-12);
  const int sel = selectHeadingBranch(b);
  EXPECT_EQ(sel, 1);
  const Eigen::Vector3d heading(std::cos(yaw), std::sin(yaw), 0.0);
  EXPECT_GT(b.branch[sel].rotation.col(0).dot(heading), 0.0);
  EXPECT_LT(b.branch[1 - sel].rotation.col(0).dot(heading), 0.0);
}

TEST(RotationMatrix, SmallAngleConstructionOrthonormalAndMatching) {
  AttitudeSampler sampler;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d rpy = sampler.next(80.0 * kDeg);
    const Eigen::Matrix3d r_true = rotationFromEulerZYX(rpy);
    const Eigen::Matrix3d r = desiredRotationSmallAngle(r_true.col(2), rpy.z());
    EXPECT_LT(maxAbs(r.transpose() * r - Eigen::Matrix3d::Identity()), 1e-12);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
    EXPECT_LT((r.col(2) - r_true.col(2)).norm(), 1e-12);  // thrust axis exact
    // The body y axis is horizontal-ish: r2 is perpendicular to the heading r1_bar.
    EXPECT_NEAR(r.col(1).dot(Eigen::Vector3d(std::cos(rpy.z()), std::sin(rpy.z()), 0)), 0.0, 1e-12);
  }
  // At small tilt it matches the Euler (large-angle) construction to second order:
  // the difference is a yaw about r3 of about phi*theta.
  for (double tilt_deg : {1.0, 3.0, 5.0}) {
    const double a = tilt_deg * kDeg;
    const Eigen::Vector3d rpy(a, -a, 0.8);
    const Eigen::Matrix3d r_true = rotationFromEulerZYX(rpy);
    const Eigen::Matrix3d r = desiredRotationSmallAngle(r_true.col(2), rpy.z());
    const double angle = rotationAngleBetween(r, r_true);
    EXPECT_LT(angle, 1.01 * a * a) << tilt_deg;
    EXPECT_LT(angle, 0.01) << tilt_deg;
  }
  // At 45 deg roll and pitch they differ visibly (the small-angle assumption is broken).
  const Eigen::Vector3d big(45 * kDeg, 45 * kDeg, 0.0);
  EXPECT_GT(rotationAngleBetween(desiredRotationSmallAngle(rotationFromEulerZYX(big).col(2), 0.0),
                                 rotationFromEulerZYX(big)),
            0.3);
}

TEST(RotationMatrix, SmallAngleEnuMatchesLectureNed) {
  // Lecture NED construction with NED r3 and NED yaw, compared through R_ned = T R_enu F.
  const double g = 9.81;
  const Eigen::Vector3d a_enu(1.5, 2.0, -0.7);
  const double yaw_enu = 0.6;
  const Eigen::Vector3d a_ned = nedFromEnu() * a_enu;
  const double yaw_ned = M_PI / 2 - yaw_enu;
  const Eigen::Vector3d r3n = (g * Eigen::Vector3d::UnitZ() - a_ned).normalized();
  const Eigen::Vector3d r1bar(std::cos(yaw_ned), std::sin(yaw_ned), 0.0);
  const Eigen::Vector3d r2n = r3n.cross(r1bar).normalized();
  Eigen::Matrix3d r_ned;
  r_ned << r2n.cross(r3n), r2n, r3n;
  const Eigen::Matrix3d r_enu = desiredRotationSmallAngle(thrustDirectionEnu(a_enu, g), yaw_enu);
  EXPECT_LT(maxAbs(rotationNedFromEnu(r_enu) - r_ned), 1e-12);
}

TEST(RotationMatrix, LargeAngleEnuMatchesLectureNed) {
  // Lecture (*) solution in NED (branch 0 as printed) vs ours in ENU.
  const double g = 9.81;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d a_enu(6.0 * u(rng), 6.0 * u(rng), 3.0 * u(rng));
    const double yaw_enu = M_PI * u(rng);
    const Eigen::Vector3d a_ned = nedFromEnu() * a_enu;
    const double psi = M_PI / 2 - yaw_enu;
    const Eigen::Vector3d r3n = (g * Eigen::Vector3d::UnitZ() - a_ned).normalized();
    const double theta_n = std::atan2(std::cos(psi) * r3n.x() + std::sin(psi) * r3n.y(), r3n.z());
    const double phi_n = std::asin(std::sin(psi) * r3n.x() - std::cos(psi) * r3n.y());
    const Eigen::Matrix3d r_ned = rz(psi) * ry(theta_n) * rx(phi_n);
    const EulerBranches b = desiredEulerLargeAngle(thrustDirectionEnu(a_enu, g), yaw_enu);
    EXPECT_LT(maxAbs(rotationNedFromEnu(b.branch[0].rotation) - r_ned), 1e-12);
    EXPECT_NEAR(b.branch[0].roll, phi_n, 1e-12);
    EXPECT_NEAR(b.branch[0].pitch, -theta_n, 1e-12);
  }
}
