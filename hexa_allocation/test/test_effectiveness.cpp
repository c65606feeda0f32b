// Effectiveness matrix against the paper's eq. (5) and the lecture's M6 / M6^dagger.
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/QR>

#include "hexa_allocation/control_allocator.h"
#include "hexa_allocation/effectiveness.h"
#include "test_util.h"

using hexa_allocation::EffectivenessMatrix;

namespace {

constexpr double kPi = 3.14159265358979323846;
const double kS3 = std::sqrt(3.0);

Eigen::MatrixXd pinv(const Eigen::MatrixXd& m) {
  return Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(m).pseudoInverse();
}

}  // namespace

TEST(Effectiveness, HexaXPaperReproducesEquation5) {
  const auto p = airframe("hexa_x_paper");
  const double l = 0.5, ct = p.thrust_coefficient, cq = p.torque_coefficient;
  ASSERT_DOUBLE_EQ(p.rotors[0].arm, l);
  // Eq. (5) as printed (rows tau_phi, tau_theta, tau_psi), rotors 1..6.
  Eigen::Matrix<double, 3, 6> printed;
  printed << -l * ct, l * ct, 0.5 * l * ct, -0.5 * l * ct, -0.5 * l * ct, 0.5 * l * ct,  //
      0, 0, kS3 / 2 * l * ct, -kS3 / 2 * l * ct, kS3 / 2 * l * ct, -kS3 / 2 * l * ct,    //
      cq, -cq, cq, -cq, -cq, cq;
  const EffectivenessMatrix b = hexa_allocation::effectivenessMatrix(p);
  ASSERT_EQ(b.cols(), 6);
  const double tol = 1e-15;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(b(hexa_allocation::kThrust, i), ct, tol * ct) << "rotor " << i + 1;
    EXPECT_NEAR(b(hexa_allocation::kRoll, i), printed(0, i), tol * l * ct) << "rotor " << i + 1;
    // DESIGN.md: the paper's pitch row is -tau_y (positive nose-up in its figures).
    EXPECT_NEAR(b(hexa_allocation::kPitch, i), -printed(1, i), tol * l * ct) << "rotor " << i + 1;
    EXPECT_NEAR(b(hexa_allocation::kYaw, i), printed(2, i), tol * cq) << "rotor " << i + 1;
  }
}

TEST(Effectiveness, FrdSwapIsAnInvolution) {
  const Eigen::Matrix4d s = hexa_allocation::fluFrdWrenchSwap();
  EXPECT_TRUE((s * s).isApprox(Eigen::Matrix4d::Identity(), 1e-15));
  EXPECT_EQ(s(0, 0), 1.0);
  EXPECT_EQ(s(1, 1), 1.0);
  EXPECT_EQ(s(2, 2), -1.0);
  EXPECT_EQ(s(3, 3), -1.0);
}

// Lecture 11, section 4: M6(c_T, c_M, d) of the '+' hexacopter in FRD and its printed
// M6^dagger(1,1,1).
TEST(Effectiveness, HexaPlusLecturePseudoInverseMatchesPrintedM6Dagger) {
  auto p = airframe("hexa_plus_lecture");
  // The YAML's angles are the lecture's clockwise azimuths converted to FLU.
  for (int i = 0; i < 6; ++i) {
    const double azimuth = i * kPi / 3.0;  // rotor 1 at the nose, then every 60 deg clockwise
    EXPECT_NEAR(
        std::remainder(p.rotors[i].angle - hexa_allocation::fluAngleFromClockwiseAzimuth(azimuth),
                       2 * kPi),
        0.0, 1e-12)
        << "rotor " << i + 1;
  }
  // M6(1, 1, 1): c_T = c_M = d = 1.
  p.thrust_coefficient = 1.0;
  p.torque_coefficient = 1.0;
  for (auto& r : p.rotors) r.arm = 1.0;

  Eigen::Matrix<double, 4, 6> m6;                  // as printed in the lecture (FRD)
  m6 << 1, 1, 1, 1, 1, 1,                          //
      0, -kS3 / 2, -kS3 / 2, 0, kS3 / 2, kS3 / 2,  //
      1, 0.5, -0.5, -1, -0.5, 0.5,                 //
      1, -1, 1, -1, 1, -1;
  Eigen::Matrix<double, 6, 4> m6_dagger;  // as printed
  m6_dagger << 1, 0, 2, 1,                //
      1, -kS3, 1, -1,                     //
      1, -kS3, -1, 1,                     //
      1, 0, -2, -1,                       //
      1, kS3, -1, 1,                      //
      1, kS3, 1, -1;
  m6_dagger /= 6.0;

  const EffectivenessMatrix b_flu = hexa_allocation::effectivenessMatrix(p);
  const EffectivenessMatrix m_frd = hexa_allocation::toFrd(b_flu);
  EXPECT_LT((m_frd - m6).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((hexa_allocation::fromFrd(m_frd) - b_flu).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((pinv(m_frd) - m6_dagger).cwiseAbs().maxCoeff(), 1e-12);

  // The allocator's own inverse (FLU) converted to FRD columns is the printed M6^dagger too.
  const hexa_allocation::PseudoInverseAllocator alloc(p);
  const Eigen::MatrixXd a_frd = alloc.allocationMatrix() * hexa_allocation::fluFrdWrenchSwap();
  EXPECT_LT((a_frd - m6_dagger).cwiseAbs().maxCoeff(), 1e-12);
}

class EveryAirframe : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryAirframe, BTimesPseudoInverseIsIdentity) {
  const auto p = airframe(GetParam());
  for (const std::string& strategy : hexa_allocation::allocatorStrategies()) {
    const auto alloc = hexa_allocation::makeAllocator(strategy, p);
    const Eigen::Matrix4d bb = alloc->effectiveness() * alloc->allocationMatrix();
    EXPECT_LT((bb - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-12)
        << GetParam() << " " << strategy << "\n"
        << bb;
    for (int a = 0; a < 4; ++a) {
      EXPECT_TRUE(alloc->axisKept()[a]);
      EXPECT_TRUE(alloc->axisControllable()[a]);
    }
    EXPECT_GT(alloc->conditionNumber(), 0.99);
    EXPECT_LT(alloc->conditionNumber(), 10.0);
  }
}

TEST_P(EveryAirframe, WrenchAuthorityIsAllRotorsAtFullSpeed) {
  const auto p = airframe(GetParam());
  const Eigen::Vector4d w = hexa_allocation::wrenchAuthority(p);
  const double w2 = p.motor.speed_max * p.motor.speed_max;
  EXPECT_NEAR(w(0), p.numRotors() * p.thrust_coefficient * w2, 1e-9 * w(0));
  int cw = 0;
  for (const auto& r : p.rotors) cw += r.spin == hexa_model::Spin::kClockwise ? 1 : 0;
  EXPECT_NEAR(w(3), std::max(cw, p.numRotors() - cw) * p.torque_coefficient * w2, 1e-9 * w(3));
  EXPECT_GT(w(1), 0.0);
  EXPECT_GT(w(2), 0.0);
}

// The Allocation's refusal rule: anything beyond 1000 x an axis' authority, in either sign, or
// non-finite; a saturating demand at the bound itself (and a 20 N m yaw step) is accepted.
TEST_P(EveryAirframe, DemandCheckRefusesOnlyAbsurdOrNonFinite) {
  const Eigen::Vector4d w = hexa_allocation::wrenchAuthority(airframe(GetParam()));
  const double f = hexa_allocation::kAbsurdDemandFactor;
  EXPECT_EQ(hexa_allocation::checkWrenchDemand(Eigen::Vector4d(w(0), 0, 0, 20.0), w), "");
  for (int a = 0; a < 4; ++a) {
    Eigen::Vector4d d = Eigen::Vector4d::Zero();
    d(a) = f * w(a);
    EXPECT_EQ(hexa_allocation::checkWrenchDemand(d, w), "") << "axis " << a;
    for (double sign : {1.0, -1.0}) {
      d(a) = sign * f * w(a) * (1.0 + 1e-9);
      const std::string why = hexa_allocation::checkWrenchDemand(d, w);
      EXPECT_EQ(why.rfind("axis " + std::to_string(a) + " demand ", 0), 0u) << why;
    }
    d(a) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(hexa_allocation::checkWrenchDemand(d, w), "non-finite value");
    d(a) = -std::numeric_limits<double>::infinity();
    EXPECT_EQ(hexa_allocation::checkWrenchDemand(d, w), "non-finite value");
  }
}

// Every airframe file in hexa_description/config.
INSTANTIATE_TEST_SUITE_P(Airframes, EveryAirframe, ::testing::ValuesIn(allAirframes()));

TEST(Effectiveness, EfficiencyScalesColumns) {
  const auto p = airframe("hexa_x_paper");
  Eigen::VectorXd eff = Eigen::VectorXd::Ones(6);
  eff(2) = 0.25;
  const EffectivenessMatrix b = hexa_allocation::effectivenessMatrix(p);
  const EffectivenessMatrix be = hexa_allocation::effectivenessMatrix(p, eff);
  EXPECT_TRUE(be.col(2).isApprox(0.25 * b.col(2)));
  EXPECT_TRUE(be.col(0).isApprox(b.col(0)));
  EXPECT_THROW(hexa_allocation::effectivenessMatrix(p, Eigen::VectorXd::Ones(5)),
               std::invalid_argument);
}
