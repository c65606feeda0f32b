// Rotation-matrix attitude controller (lecture 11 section 3, Lee et al. 2010).
#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "hexa_control/rotation_matrix.h"
#include "hexa_control/so3_attitude.h"

using namespace hexa_control;

namespace {

Eigen::Matrix3d inertia() { return Eigen::Vector3d(0.2972, 0.2921, 0.5823).asDiagonal(); }

Eigen::Matrix3d expm(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).matrix();
}

}  // namespace

TEST(So3Attitude, ErrorIsSinOfAngleAboutAxis) {
  // R = R_d exp(a n^): e_R = sin(a) n (body axes), Psi = 1 - cos(a).
  const Eigen::Matrix3d r_d = rotationFromEulerZYX(Eigen::Vector3d(0.2, -0.1, 1.0));
  const Eigen::Vector3d n = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
  for (double a : {0.01, 0.5, 1.2, 2.5}) {
    const Eigen::Matrix3d r = r_d * expm(a * n);
    EXPECT_LT((attitudeError(r, r_d) - std::sin(a) * n).norm(), 1e-12);
    EXPECT_NEAR(attitudeErrorFunction(r, r_d), 1.0 - std::cos(a), 1e-12);
  }
  EXPECT_LT(attitudeError(r_d, r_d).norm(), 1e-15);
}

TEST(So3Attitude, TorqueLawTerms) {
  So3Gains g;
  g.k_r = Eigen::Vector3d(3.0, 4.0, 5.0);
  g.k_omega = Eigen::Vector3d(0.5, 0.6, 0.7);
  g.cancel_inertial_coupling = false;
  g.feedforward = false;
  So3AttitudeController pd(inertia(), g);
  const Eigen::Matrix3d r = rotationFromEulerZYX(Eigen::Vector3d(0.1, 0.2, 0.3));
  So3Reference ref;
  ref.rotation = rotationFromEulerZYX(Eigen::Vector3d(-0.1, 0.05, 0.2));
  ref.angular_velocity = Eigen::Vector3d(0.3, -0.2, 0.1);
  ref.angular_acceleration = Eigen::Vector3d(1.0, 0.5, -0.5);
  const Eigen::Vector3d omega(0.4, 0.1, -0.3);
  const So3Output o = pd.torque(r, omega, ref);
  ASSERT_TRUE(o.valid);
  const Eigen::Vector3d e_r =
      0.5 * vee(ref.rotation.transpose() * r - r.transpose() * ref.rotation);
  const Eigen::Vector3d e_w = omega - r.transpose() * ref.rotation * ref.angular_velocity;
  EXPECT_LT((o.e_r - e_r).norm(), 1e-15);
  EXPECT_LT((o.e_omega - e_w).norm(), 1e-15);
  const Eigen::Vector3d tau_pd = -g.k_r.cwiseProduct(e_r) - g.k_omega.cwiseProduct(e_w);
  EXPECT_LT((o.torque - tau_pd).norm(), 1e-14);

  // Lecture's nonlinear form: - J (hat(omega) R^T R_d omega_d - R^T R_d omega_d').
  g.feedforward = true;
  pd.setGains(g);
  const Eigen::Matrix3d rt_rd = r.transpose() * ref.rotation;
  const Eigen::Vector3d ff =
      -inertia() * (hat(omega) * rt_rd * ref.angular_velocity - rt_rd * ref.angular_acceleration);
  EXPECT_LT((pd.torque(r, omega, ref).torque - (tau_pd + ff)).norm(), 1e-14);
  // Lee et al.: + omega x J omega.
  g.cancel_inertial_coupling = true;
  pd.setGains(g);
  EXPECT_LT(
      (pd.torque(r, omega, ref).torque - (tau_pd + ff + omega.cross(inertia() * omega))).norm(),
      1e-14);
}

TEST(So3Attitude, RateCommand) {
  So3AttitudeController c(inertia(),
                          So3Gains::fromBandwidth(inertia(), Eigen::Vector3d::Constant(10),
                                                  Eigen::Vector3d::Constant(0.8)));
  EXPECT_NEAR(c.gains().k_r.x(), 0.2972 * 100.0, 1e-12);
  EXPECT_NEAR(c.gains().k_omega.z(), 0.5823 * 16.0, 1e-12);
  const Eigen::Matrix3d r = rotationFromEulerZYX(Eigen::Vector3d(0.1, 0.0, 0.0));
  So3Reference ref;  // level
  bool valid = false;
  const Eigen::Vector3d w = c.rateCommand(r, ref, Eigen::Vector3d::Constant(5.0), &valid);
  EXPECT_TRUE(valid);
  EXPECT_NEAR(w.x(), -5.0 * std::sin(0.1), 1e-12);  // rolls back
  EXPECT_NEAR(w.y(), 0.0, 1e-15);
}

TEST(So3Attitude, BadInputZeroTorque) {
  So3AttitudeController c(inertia(),
                          So3Gains::fromBandwidth(inertia(), Eigen::Vector3d::Constant(10),
                                                  Eigen::Vector3d::Constant(0.8)));
  So3Reference ref;
  Eigen::Matrix3d not_rotation = Eigen::Matrix3d::Identity();
  not_rotation(0, 0) = 1.5;
  EXPECT_FALSE(c.torque(not_rotation, Eigen::Vector3d::Zero(), ref).valid);
  EXPECT_EQ(c.torque(not_rotation, Eigen::Vector3d::Zero(), ref).torque, Eigen::Vector3d::Zero());
  EXPECT_FALSE(c.torque(Eigen::Matrix3d::Identity(), Eigen::Vector3d(NAN, 0, 0), ref).valid);
  ref.rotation = -Eigen::Matrix3d::Identity();  // det = -1: a reflection
  EXPECT_FALSE(c.torque(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), ref).valid);
  bool valid = true;
  EXPECT_EQ(c.rateCommand(Eigen::Matrix3d::Identity(), ref, Eigen::Vector3d::Ones(), &valid),
            Eigen::Vector3d::Zero());
  EXPECT_FALSE(valid);
  EXPECT_THROW(So3AttitudeController(Eigen::Matrix3d::Zero(), So3Gains()), std::invalid_argument);
  So3Gains bad;
  bad.k_r.x() = -1.0;
  EXPECT_THROW(So3AttitudeController(inertia(), bad), std::invalid_argument);
}

TEST(So3Attitude, RigidBodyLargeAngleRecoveryAndTracking) {
  // J w' = tau - w x J w, R' = R hat(w), integrated with small steps: from a 150 deg error the
  // controller converges (almost-global), and it tracks a rotating R_d with the feed-forward.
  const Eigen::Matrix3d j = inertia();
  So3AttitudeController c(j, So3Gains::fromBandwidth(j, Eigen::Vector3d::Constant(12.0),
                                                     Eigen::Vector3d::Constant(0.9)));
  const double dt = 1e-4;
  Eigen::Matrix3d r = expm(Eigen::Vector3d(2.618, 0.3, 0.0));  // 151 deg from R_d = I
  Eigen::Vector3d w = Eigen::Vector3d(0.5, -0.5, 1.0);
  So3Reference ref;
  for (int k = 0; k < 30000; ++k) {  // 3 s
    const So3Output o = c.torque(r, w, ref);
    ASSERT_TRUE(o.valid);
    w += dt * j.inverse() * (o.torque - w.cross(j * w));
    r = r * expm(dt * w);
  }
  EXPECT_LT(rotationAngleBetween(r, ref.rotation), 1e-3);
  // Tracking a coning R_d(t) = Rz(t) Rx(0.4): omega_d = Rx(0.4)^T e3 (constant body rate).
  const Eigen::Matrix3d rx = expm(Eigen::Vector3d(0.4, 0, 0));
  const Eigen::Vector3d omega_d = rx.transpose() * Eigen::Vector3d::UnitZ();
  double worst_late = 0.0;
  for (int k = 0; k < 40000; ++k) {  // 4 s
    const double t = k * dt;
    ref.rotation = expm(Eigen::Vector3d(0, 0, t)) * rx;
    ref.angular_velocity = omega_d;
    ref.angular_acceleration.setZero();
    const So3Output o = c.torque(r, w, ref);
    if (t > 3.0) worst_late = std::max(worst_late, rotationAngleBetween(r, ref.rotation));
    w += dt * j.inverse() * (o.torque - w.cross(j * w));
    r = r * expm(dt * w);
  }
  EXPECT_LT(worst_late, 1e-3);
}
