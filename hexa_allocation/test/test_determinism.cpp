// The prioritized allocation is a function of the demand alone, bit for bit: no history, no
// warm start, no dependence on what was allocated before or how often. Demands and rotor speeds
// (%.17g) of the live golden_position run (quad_x, PID, position mode, streamed circle) around
// the steps where a replay process was reported to diverge (983, 1523); all saturate yaw.
#include <cfenv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "hexa_allocation/control_allocator.h"
#include "test_util.h"

namespace {

struct Recorded {
  int step;
  double demand[4];  // thrust, tau_x, tau_y, tau_z
  double speeds[4];  // rad/s, what the live allocator produced
};

const std::vector<Recorded> kRecorded = {
    {978,
     {19.130121935785752, -0.028798510021080692, -0.04567574422371979, 0.29378255654643454},
     {174.78786899930807, 96.797745808664402, 920.89960211270454, 918.2897551728737}},
    {979,
     {19.135910961825811, 0.10464394211466577, -0.073603783784878474, -0.66851209746294626},
     {913.02620968846895, 917.84797017698975, 230.64017905152684, 50}},
    {980,
     {19.144152850925991, -0.28811883481617701, 0.076561430089026952, 0.19581897408830026},
     {433.62262751665889, 357.5754280110117, 810.21483216201773, 871.87480545016081}},
    {981,
     {19.149609431960304, -0.2930618064127547, 0.16767792065765263, -0.3754768842723335},
     {903.4984218179635, 883.54363198010071, 50, 365.42794206799806}},
    {982,
     {19.154569914283019, -0.044729951276198388, 0.04459849888561071, 0.37197820755577238},
     {50.372472378964424, 50, 922.76817863871622, 936.43298939635952}},
    {983,
     {19.159765245230993, 0.14024855738991709, -0.097503080426674604, -0.70152199993211317},
     {908.05838956329671, 914.72791015458245, 264.79844851542612, 50}},
    {984,
     {19.165258328795097, 0.052101658310931165, -0.0069558811215132549, 0.14177677027271107},
     {477.43757201227652, 490.69991644238019, 800.77332934591789, 790.21614149909237}},
    {985,
     {19.170213578278439, -0.053540829678611457, 0.090368480214837538, -0.27280903426733011},
     {901.0284979694527, 906.82214019270054, 172.84877958618853, 266.09304502198881}},
    {986,
     {19.174522686605716, -0.0079298302438808727, 0.044558542964754949, 0.469346559525749},
     {50, 113.65500645874803, 923.28365175605109, 931.33278680160504}},
    {987,
     {19.178987504164557, 0.019610119289710473, -0.037361693402428099, -0.56943067622842425},
     {927.22717531687249, 924.50071042834861, 136.75956830811228, 50}},
    {988,
     {19.183844298281439, -0.036592558818737138, -0.029809503622201972, 0.3574974705112966},
     {146.23682196782698, 50, 924.73784136036477, 925.78033209219097}},
    {1518,
     {21.643989774187609, 0.12494614288368464, 0.11323820602278392, 0.47874744433335997},
     {50, 265.03072346010117, 971.93637664848609, 970.22188267991055}},
    {1519,
     {21.647070953874891, 0.12414505924686386, -0.077299548317744743, -0.47460191229730475},
     {970.41112693574814, 977.2517302098812, 244.52453163867, 50}},
    {1520,
     {21.658034217293203, -0.33703273259665212, -0.31991888798042095, 0.48983919021243022},
     {435.13401058529092, 50, 938.96064695424388, 941.54893281807063}},
    {1521,
     {21.660910072445436, -0.21885786609724717, -0.020653509847440576, -0.3321163654933032},
     {991.71854840133653, 956.75857934592284, 50, 242.63284315433384}},
    {1522,
     {21.663627287862564, 0.12574576066758131, 0.10728625836275375, 0.62639803239450198},
     {50, 262.25164622685412, 973.26341286248567, 970.56254824442578}},
    {1523,
     {21.666349174526253, 0.14654174072172002, -0.064391614159353211, -0.33697354676320113},
     {967.57444213512588, 979.57356439861542, 249.98182386602141, 50}},
    {1524,
     {21.669066764240434, -0.062897199803270368, -0.063284360458783981, 0.61723872557160553},
     {195.92578388037421, 50, 979.85323276451936, 979.79704356443767}},
    {1525,
     {21.671846499594654, -0.078366138170535213, 0.11775420954864255, -0.39202134008917938},
     {971.9240828238427, 977.6700179752404, 50, 241.40834713348121}},
    {1526,
     {21.674693577441911, 0.11449014061274709, 0.10601732669070604, 0.57173476922976763},
     {50, 255.37003814685158, 973.70596223360462, 972.46777515649546}},
    {1527,
     {21.677541230710034, 0.11888856608701899, -0.081701314176813589, -0.39332306164903791},
     {971.89067493717903, 977.31663085750733, 244.02695791205983, 50}},
    {1528,
     {21.680385392613381, -0.078830525655354339, -0.076256043385746916, 0.56904577355210639},
     {215.8881613151712, 50, 977.80006354516092, 978.17440414317741}},
};

Eigen::Vector4d demandOf(const Recorded& r) {
  return Eigen::Vector4d(r.demand[0], r.demand[1], r.demand[2], r.demand[3]);
}

// Bit-for-bit equality (0.0 == -0.0 would hide a sign; NaN never equal).
::testing::AssertionResult sameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << "sizes differ";
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    std::uint64_t ua = 0, ub = 0;
    std::memcpy(&ua, &a(i), sizeof ua);
    std::memcpy(&ub, &b(i), sizeof ub);
    if (ua != ub) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "rotor %ld: %.17g vs %.17g (diff %.3g)", static_cast<long>(i),
                    a(i), b(i), a(i) - b(i));
      return ::testing::AssertionFailure() << buf;
    }
  }
  return ::testing::AssertionSuccess();
}

Eigen::VectorXd speedsOf(const Recorded& r) {
  Eigen::VectorXd v(4);
  v << r.speeds[0], r.speeds[1], r.speeds[2], r.speeds[3];
  return v;
}

std::unique_ptr<hexa_allocation::ControlAllocator> quad() {
  return hexa_allocation::makeAllocator("prioritized", airframe("quad_x"));
}

}  // namespace

// A fresh allocator, given only that one demand, reproduces the live recording bit for bit.
TEST(PrioritizedDeterminism, FreshAllocatorReproducesRecording) {
  for (const Recorded& r : kRecorded) {
    EXPECT_TRUE(sameBits(quad()->allocate(demandOf(r)).rotor_speeds, speedsOf(r)))
        << "step " << r.step;
  }
}

// One allocator fed the excerpt in order, each demand twice (a re-sent answer), in reverse and
// after unrelated demands (zero, random, far beyond the authority, non-finite): always the same.
TEST(PrioritizedDeterminism, NoHistory) {
  auto alloc = quad();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector4d auth = hexa_allocation::wrenchAuthority(alloc->params());
  for (int pass = 0; pass < 4; ++pass) {
    for (std::size_t k = 0; k < kRecorded.size(); ++k) {
      const Recorded& r = kRecorded[pass == 1 ? kRecorded.size() - 1 - k : k];
      if (pass == 2) alloc->allocate(Eigen::Vector4d::Zero());
      if (pass == 3) {
        alloc->allocate(Eigen::Vector4d(auth(0) * (0.5 + u(rng)), 3 * auth(1) * u(rng),
                                        3 * auth(2) * u(rng), 3 * auth(3) * u(rng)));
        alloc->allocate(Eigen::Vector4d(std::nan(""), 1e300, -1e300, 0.0));
      }
      const Eigen::VectorXd first = alloc->allocate(demandOf(r)).rotor_speeds;
      const Eigen::VectorXd again = alloc->allocate(demandOf(r)).rotor_speeds;
      EXPECT_TRUE(sameBits(first, speedsOf(r))) << "pass " << pass << " step " << r.step;
      EXPECT_TRUE(sameBits(again, first)) << "pass " << pass << " step " << r.step << " twice";
    }
  }
}

// After a rotor fault and its repair (the allocator rebuilds its workspace) and after a strategy
// round trip, the answer is the fresh one again.
TEST(PrioritizedDeterminism, SameAfterFaultAndRepair) {
  auto alloc = quad();
  for (const Recorded& r : kRecorded) alloc->allocate(demandOf(r));
  alloc->setRotorEfficiency(2, 0.0);
  for (const Recorded& r : kRecorded) alloc->allocate(demandOf(r));
  alloc->setRotorEfficiency(2, 1.0);
  for (const Recorded& r : kRecorded) {
    EXPECT_TRUE(sameBits(alloc->allocate(demandOf(r)).rotor_speeds, speedsOf(r)))
        << "step " << r.step;
  }
}

// The solution at these demands is not a numerical accident: one ulp of any demand component,
// or another rounding mode, moves no rotor by more than 1e-6 rad/s (a different vertex would be
// 1e-2 or more away).
TEST(PrioritizedDeterminism, WellConditionedAtTheDivergingSteps) {
  auto alloc = quad();
  for (const Recorded& r : kRecorded) {
    const Eigen::VectorXd ref = speedsOf(r);
    for (int a = 0; a < 4; ++a) {
      for (double dir : {-1.0, 1.0}) {
        Eigen::Vector4d w = demandOf(r);
        w(a) = std::nextafter(w(a), dir * HUGE_VAL);
        EXPECT_LT((alloc->allocate(w).rotor_speeds - ref).cwiseAbs().maxCoeff(), 1e-6)
            << "step " << r.step << " axis " << a;
      }
    }
    for (int mode : {FE_UPWARD, FE_DOWNWARD, FE_TOWARDZERO}) {
      std::fesetround(mode);
      const Eigen::VectorXd x = alloc->allocate(demandOf(r)).rotor_speeds;
      std::fesetround(FE_TONEAREST);
      EXPECT_LT((x - ref).cwiseAbs().maxCoeff(), 1e-6) << "step " << r.step << " mode " << mode;
    }
  }
}
