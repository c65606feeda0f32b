#include "hexa_allocation/control_allocator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "bounded_lp.h"
#include "small_lp.h"

namespace hexa_allocation {

namespace {

// Rank / conditioning guard: an axis set whose axis-normalised effectiveness has a larger
// condition number than this is not inverted; the lowest-priority axis is dropped instead.
constexpr double kMaxConditionNumber = 100.0;
// An axis row (normalised) shorter than this has no authority at all.
constexpr double kNoAuthority = 1e-12;
// Feasibility tolerance of the normalised problem (rotor variable x = omega^2 / speed_max^2).
constexpr double kTolerance = 1e-12;
// Bound on the free yaw variable when yaw is not controllable (normalised yaw; 1 is the whole
// yaw authority of the healthy vehicle, so this never binds before the rotor limits do).
constexpr double kFreeYawBound = 4.0;
// A demand is "met" when the achieved value is this close (fraction of the axis authority).
constexpr double kSaturationTolerance = 1e-7;
// Demands are bounded to this multiple of the axis authority before any strategy sees them
// (= the nodelet's absurd-demand limit, so nothing changes for a demand it accepts): keeps the
// normalised problem finite for any finite input (e.g. 1e308 / an authority below 1 is inf).
constexpr double kDemandLimit = 1000.0;

// d / scale bounded to +-limit, without ever forming an overflowing quotient.
double boundedRatio(double d, double scale, double limit) {
  if (std::abs(d) >= limit * scale) return std::copysign(limit, d);
  return d / scale;
}

// Normalised demand: each axis divided by its authority, thrust and yaw bounded to kDemandLimit,
// roll and pitch scaled together so that the larger is at most kDemandLimit (direction kept).
Eigen::Vector4d normalisedDemand(const Eigen::Vector4d& d, const Eigen::Vector4d& scale) {
  Eigen::Vector4d wn;
  wn(kThrust) = boundedRatio(d(kThrust), scale(kThrust), kDemandLimit);
  wn(kYaw) = boundedRatio(d(kYaw), scale(kYaw), kDemandLimit);
  const double big = std::max(std::abs(d(kRoll)), std::abs(d(kPitch)));
  if (big == 0.0) {
    wn(kRoll) = wn(kPitch) = 0.0;
    return wn;
  }
  // Both scaled by the same power of two to order 1 first (exact), then divided.
  const int e = std::ilogb(big);
  const double r = std::ldexp(d(kRoll), -e) / scale(kRoll);
  const double p = std::ldexp(d(kPitch), -e) / scale(kPitch);
  const double q = std::max(std::abs(r), std::abs(p));
  // The normalised size is q 2^e (inf when it overflows: then certainly beyond the limit).
  if (std::ldexp(q, e) > kDemandLimit) {
    wn(kRoll) = r * (kDemandLimit / q);
    wn(kPitch) = p * (kDemandLimit / q);
  } else {
    wn(kRoll) = std::ldexp(r, e);
    wn(kPitch) = std::ldexp(p, e);
  }
  return wn;
}

double conditionOf(const Eigen::MatrixXd& m) {
  if (m.rows() == 0) return 0.0;
  if (m.rows() > m.cols()) return std::numeric_limits<double>::infinity();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  const Eigen::VectorXd& s = svd.singularValues();
  const double smin = s(s.size() - 1);
  if (!(smin > 0.0)) return std::numeric_limits<double>::infinity();
  return s(0) / smin;
}

std::vector<int> axisList(const std::array<bool, kNumAxes>& use) {
  std::vector<int> rows;
  for (int a = 0; a < kNumAxes; ++a) {
    if (use[static_cast<std::size_t>(a)]) rows.push_back(a);
  }
  return rows;
}

Eigen::MatrixXd selectRows(const Eigen::MatrixXd& m, const std::vector<int>& rows) {
  Eigen::MatrixXd r(static_cast<Eigen::Index>(rows.size()), m.cols());
  for (std::size_t i = 0; i < rows.size(); ++i)
    r.row(static_cast<Eigen::Index>(i)) = m.row(rows[i]);
  return r;
}

// n x 4 pseudo-inverse of the rows `use` of m; the columns of the other axes are zero.
Eigen::Matrix<double, Eigen::Dynamic, kNumAxes> pseudoInverseOnAxes(
    const Eigen::MatrixXd& m, const std::array<bool, kNumAxes>& use) {
  Eigen::Matrix<double, Eigen::Dynamic, kNumAxes> p =
      Eigen::Matrix<double, Eigen::Dynamic, kNumAxes>::Zero(m.cols(), kNumAxes);
  const std::vector<int> rows = axisList(use);
  if (rows.empty() || m.cols() == 0) return p;
  const Eigen::MatrixXd pinv =
      Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(selectRows(m, rows)).pseudoInverse();
  for (std::size_t i = 0; i < rows.size(); ++i)
    p.col(rows[i]) = pinv.col(static_cast<Eigen::Index>(i));
  return p;
}

}  // namespace

ControlAllocator::ControlAllocator(const hexa_model::VehicleParams& params) : params_(params) {
  params_.validate();
  b_nominal_ = effectivenessMatrix(params_);
  efficiency_ = Eigen::VectorXd::Ones(params_.numRotors());
  axis_scale_ = wrenchAuthority(params_);
  for (int a = 0; a < kNumAxes; ++a) {
    if (!(axis_scale_(a) > 0.0)) axis_scale_(a) = 1.0;  // e.g. c_Q = 0: the axis row is zero
  }
  recompute();
}

void ControlAllocator::setRotorEfficiency(int rotor_index, double efficiency) {
  if (rotor_index < 0 || rotor_index >= numRotors()) {
    throw std::out_of_range("setRotorEfficiency: rotor index " + std::to_string(rotor_index) +
                            " outside 0.." + std::to_string(numRotors() - 1));
  }
  if (!std::isfinite(efficiency) || efficiency < 0.0 || efficiency > 1.0) {
    throw std::invalid_argument("setRotorEfficiency: efficiency must be in [0, 1]");
  }
  efficiency_(rotor_index) = efficiency;
  recompute();
}

void ControlAllocator::setYawMargin(double yaw_margin) {
  if (!std::isfinite(yaw_margin) || yaw_margin < 0.0 || yaw_margin > 1.0) {
    throw std::invalid_argument("setYawMargin: yaw_margin must be in [0, 1]");
  }
  yaw_margin_ = yaw_margin;
}

EffectivenessMatrix ControlAllocator::effectiveness() const {
  return effectivenessMatrix(params_, efficiency_);
}

Eigen::MatrixXd ControlAllocator::allocationMatrix() const {
  const double w2 = params_.motor.speed_max * params_.motor.speed_max;
  Eigen::MatrixXd full = Eigen::MatrixXd::Zero(numRotors(), kNumAxes);
  for (std::size_t j = 0; j < healthy_.size(); ++j) {
    full.row(healthy_[j]) =
        w2 * p_.row(static_cast<Eigen::Index>(j)).array() / axis_scale_.transpose().array();
  }
  return full;
}

void ControlAllocator::recompute() {
  ++generation_;
  healthy_.clear();
  for (int i = 0; i < numRotors(); ++i) {
    if (efficiency_(i) > 0.0) healthy_.push_back(i);
  }
  const int nh = static_cast<int>(healthy_.size());
  const double w2 = params_.motor.speed_max * params_.motor.speed_max;
  m_.resize(kNumAxes, nh);
  for (int j = 0; j < nh; ++j) {
    const int i = healthy_[static_cast<std::size_t>(j)];
    m_.col(j) = (b_nominal_.col(i) * efficiency_(i) * w2).cwiseQuotient(axis_scale_);
  }
  const double ratio = params_.motor.speed_min / params_.motor.speed_max;
  x_min_ = Eigen::VectorXd::Constant(nh, ratio * ratio);
  x_max_ = Eigen::VectorXd::Ones(nh);

  // Rank / conditioning guard. Priority (kept longest first): thrust, roll and pitch, yaw.
  std::array<bool, kNumAxes> kept{};
  for (int a = 0; a < kNumAxes; ++a) {
    kept[static_cast<std::size_t>(a)] = nh > 0 && m_.row(a).norm() > kNoAuthority;
  }
  auto cond = [&](const std::array<bool, kNumAxes>& use) {
    return conditionOf(selectRows(m_, axisList(use)));
  };
  while (cond(kept) > kMaxConditionNumber) {
    if (kept[kYaw]) {
      kept[kYaw] = false;
    } else if (kept[kRoll] && kept[kPitch]) {
      auto no_roll = kept, no_pitch = kept;
      no_roll[kRoll] = false;
      no_pitch[kPitch] = false;
      if (cond(no_roll) <= cond(no_pitch)) {
        kept = no_roll;
      } else {
        kept = no_pitch;
      }
    } else if (kept[kRoll] || kept[kPitch]) {
      kept[kRoll] = kept[kPitch] = false;
    } else {
      kept[kThrust] = false;  // not even thrust is invertible: nothing left to control
      break;
    }
  }
  axis_kept_ = kept;
  condition_number_ = cond(kept);
  p_ = pseudoInverseOnAxes(m_, kept);

  // Controllability: around the reference (hover) thrust with the other torques at zero, can the
  // axis be pushed both ways inside the rotor limits? A full-rank B is not enough: the PNPNPN
  // hexacopter with one failed rotor keeps rank 4 but its yaw torque cannot reach zero.
  const double max_thrust = m_.row(kThrust).sum();  // all healthy rotors at speed_max, normalised
  const double t_ref =
      std::min(params_.mass * params_.gravity / axis_scale_(kThrust), 0.5 * max_thrust);
  axis_controllable_ = kept;
  for (int axis : {kRoll, kPitch, kYaw}) {
    if (!kept[static_cast<std::size_t>(axis)]) continue;
    // Axes of equal or higher priority are held (thrust, the other of roll/pitch); yaw, the
    // lowest priority, is free while roll or pitch is examined.
    std::vector<int> rows;
    for (int a : axisList(kept)) {
      if (a != axis && (a != kYaw || axis == kYaw)) rows.push_back(a);
    }
    const Eigen::MatrixXd e = selectRows(m_, rows);
    Eigen::VectorXd e_rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t r = 0; r < rows.size(); ++r) {
      if (rows[r] == kThrust) e_rhs(static_cast<Eigen::Index>(r)) = t_ref;
    }
    // Exact LP (bounded simplex, bounded_lp.h): the range of the axis over the rotor box with
    // the held rows fixed. One +-pair column per row: artificials on the held rows (phase 1),
    // the axis value on the examined row, free slack on the rows neither held nor examined.
    detail::BoundedLp lp;
    lp.resize(nh);
    lp.a.leftCols(nh) = m_;
    lp.b.setZero();
    lp.lower.head(nh) = x_min_;
    lp.upper.head(nh) = x_max_;
    lp.upper.tail(2 * kNumAxes).setConstant(1e6);
    Eigen::VectorXd phase1 = Eigen::VectorXd::Zero(lp.columns());
    for (int a : rows) {
      if (a == kThrust) lp.b(a) = t_ref;
      phase1(lp.pairColumn(a, +1)) = phase1(lp.pairColumn(a, -1)) = 1.0;
    }
    lp.start(Eigen::Matrix<bool, Eigen::Dynamic, 1>::Constant(nh, false));
    lp.minimise(phase1, 200);
    if (phase1.dot(lp.z) > 1e-12) {
      // The reference thrust cannot be held with zero torques.
      axis_controllable_[static_cast<std::size_t>(axis)] = false;
      continue;
    }
    for (int a : rows) {
      lp.fix(lp.pairColumn(a, +1), 0.0);
      lp.fix(lp.pairColumn(a, -1), 0.0);
    }
    // Row: M_a x + v+ - v- = 0, so the axis value is v- - v+.
    Eigen::VectorXd up = Eigen::VectorXd::Zero(lp.columns());
    up(lp.pairColumn(axis, +1)) = 1.0;
    up(lp.pairColumn(axis, -1)) = -1.0;
    lp.minimise(up, 200);
    const double hi = m_.row(axis).dot(lp.z.head(nh));
    lp.minimise(-up, 200);
    const double lo = m_.row(axis).dot(lp.z.head(nh));
    axis_controllable_[static_cast<std::size_t>(axis)] = hi > 1e-9 && lo < -1e-9;
  }
  // The plain inverse leaves out a yaw axis that cannot be reached (it would only corrupt the
  // others when clipped); roll and pitch are left out only by the rank guard.
  auto inverted = kept;
  inverted[kYaw] = kept[kYaw] && axis_controllable_[kYaw];
  p_controllable_ = pseudoInverseOnAxes(m_, inverted);
}

AllocationResult ControlAllocator::allocate(const Eigen::Vector4d& demand_in) const {
  AllocationResult r;
  Eigen::Vector4d demand = demand_in;
  if (!demand.allFinite()) {
    // Documented safe output: the non-finite components are allocated as 0 (no torque about
    // that axis, or no thrust demand: idle), the finite ones as given.
    r.input_non_finite = true;
    ++non_finite_inputs_;
    for (int a = 0; a < kNumAxes; ++a) {
      if (!std::isfinite(demand(a))) demand(a) = 0.0;
    }
  }
  r.demanded = demand_in;
  r.rotor_speeds = Eigen::VectorXd::Zero(numRotors());
  r.rotor_saturated.assign(static_cast<std::size_t>(numRotors()), false);
  r.axis_controllable = axis_controllable_;
  r.condition_number = condition_number_;
  if (!healthy_.empty()) {
    const Eigen::Vector4d wn = normalisedDemand(demand, axis_scale_);
    Eigen::VectorXd x = solve(wn).cwiseMax(x_min_).cwiseMin(x_max_);
    // Last line of defence: a strategy must never hand a non-finite rotor value on.
    for (Eigen::Index j = 0; j < x.size(); ++j) {
      if (!std::isfinite(x(j))) x(j) = x_min_(j);
    }
    for (std::size_t j = 0; j < healthy_.size(); ++j) {
      const Eigen::Index jj = static_cast<Eigen::Index>(j);
      r.rotor_speeds(healthy_[j]) = params_.motor.speed_max * std::sqrt(x(jj));
      r.rotor_saturated[static_cast<std::size_t>(healthy_[j])] =
          x(jj) <= x_min_(jj) + kTolerance || x(jj) >= x_max_(jj) - kTolerance;
    }
  }
  r.achieved = effectiveness() * r.rotor_speeds.cwiseAbs2();
  for (int a = 0; a < kNumAxes; ++a) {
    // Halved before the difference: no overflow for demands near +-DBL_MAX.
    r.axis_saturated[static_cast<std::size_t>(a)] =
        std::abs(0.5 * r.achieved(a) - 0.5 * demand(a)) >
        0.5 * kSaturationTolerance * axis_scale_(a);
  }
  return r;
}

Eigen::VectorXd PseudoInverseAllocator::solve(const Eigen::Vector4d& wn) const {
  return p_controllable_ * wn;
}

Eigen::VectorXd SequentialDesaturationAllocator::solve(const Eigen::Vector4d& wn) const {
  Eigen::VectorXd x_full = p_ * wn;  // not const: returned by move
  if ((x_full.array() >= x_min_.array() - kTolerance).all() &&
      (x_full.array() <= x_max_.array() + kTolerance).all()) {
    return x_full;  // the whole demand fits
  }
  const bool yaw_kept = axis_kept_[kYaw];
  const bool yaw_controllable = axis_controllable_[kYaw];
  const double margin = yaw_controllable ? yaw_margin_ : 0.0;

  // Rotor variable x = s * a + t * p_thrust + k * p_yaw:
  //   a     roll/pitch demand (+ the protected yaw fraction), scaled by s in [0, 1] so that its
  //         direction is kept (the lecture's sat_gd idea applied to the torque);
  //   t     normalised thrust, free in [0, 1] (moved only as far as needed);
  //   k     remaining yaw: between 0 and the unprotected demand when yaw is controllable (given
  //         up, never reversed), free when it is not (any yaw that keeps the rest feasible).
  const Eigen::VectorXd a = p_.col(kRoll) * wn(kRoll) + p_.col(kPitch) * wn(kPitch) +
                            (yaw_kept ? Eigen::VectorXd(p_.col(kYaw) * margin * wn(kYaw))
                                      : Eigen::VectorXd::Zero(x_full.size()));
  const Eigen::VectorXd p_t = p_.col(kThrust);
  const Eigen::VectorXd p_y =
      yaw_kept ? Eigen::VectorXd(p_.col(kYaw)) : Eigen::VectorXd::Zero(x_full.size());
  double k_lo = 0.0, k_hi = 0.0, k_target = 0.0;
  if (yaw_kept && yaw_controllable) {
    k_target = (1.0 - margin) * wn(kYaw);
    k_lo = std::min(0.0, k_target);
    k_hi = std::max(0.0, k_target);
  } else if (yaw_kept) {
    k_target = wn(kYaw);
    k_lo = -kFreeYawBound;
    k_hi = kFreeYawBound;
  }
  const double t_hi = axis_kept_[kThrust] ? 1.0 : 0.0;

  const Eigen::Index n = x_full.size();
  Eigen::MatrixXd g(2 * n + 6, 3);
  Eigen::VectorXd h(2 * n + 6);
  g.topRows(n) << a, p_t, p_y;
  g.middleRows(n, n) << -a, -p_t, -p_y;
  h.head(n) = x_max_;
  h.segment(n, n) = -x_min_;
  g.bottomRows(6) << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  h.tail(6) << 1.0, 0.0, t_hi, 0.0, k_hi, -k_lo;

  // 1. Largest roll/pitch fraction s reachable with any thrust and admissible yaw.
  const auto best_s = detail::maximiseOverVertices(Eigen::Vector3d(1, 0, 0), g, h, kTolerance);
  if (!best_s) return x_full;  // nothing fits (rotor limits): clipped pseudo-inverse
  const double s = (*best_s)(0);

  // 2. Thrust as close to the demand as s allows.
  const Eigen::MatrixXd g2 = g.rightCols(2);
  const Eigen::VectorXd h2 = h - g.col(0) * s + Eigen::VectorXd::Constant(h.size(), kTolerance);
  const auto t_max = detail::maximiseOverVertices(Eigen::Vector2d(1, 0), g2, h2, kTolerance);
  const auto t_min = detail::maximiseOverVertices(Eigen::Vector2d(-1, 0), g2, h2, kTolerance);
  double t = (*best_s)(1);
  if (t_max && t_min) t = std::clamp(wn(kThrust), (*t_min)(0), (*t_max)(0));

  // 3. Yaw as close to its target as the remaining room allows.
  double lo = k_lo, hi = k_hi;
  for (Eigen::Index r = 0; r < 2 * n; ++r) {
    const double coeff = g(r, 2);
    const double room = h(r) - g(r, 0) * s - g(r, 1) * t;
    if (coeff > 1e-15) {
      hi = std::min(hi, room / coeff);
    } else if (coeff < -1e-15) {
      lo = std::max(lo, room / coeff);
    }
  }
  const double k = lo <= hi ? std::clamp(k_target, lo, hi) : 0.5 * (lo + hi);
  return s * a + t * p_t + k * p_y;
}

std::vector<std::string> allocatorStrategies() {
  return {"prioritized", "sequential_desaturation", "pseudo_inverse", "wls", "airmode"};
}

std::unique_ptr<ControlAllocator> makeAllocator(const std::string& strategy,
                                                const hexa_model::VehicleParams& params) {
  if (strategy == "pseudo_inverse") return std::make_unique<PseudoInverseAllocator>(params);
  if (strategy == "sequential_desaturation") {
    return std::make_unique<SequentialDesaturationAllocator>(params);
  }
  if (strategy == "prioritized") return std::make_unique<PrioritizedAllocator>(params);
  if (strategy == "wls") return std::make_unique<WlsAllocator>(params);
  if (strategy == "airmode") return std::make_unique<AirmodeAllocator>(params);
  std::string names;
  for (const std::string& s : allocatorStrategies()) names += (names.empty() ? "" : ", ") + s;
  throw std::invalid_argument("unknown allocation strategy '" + strategy + "' (" + names + ")");
}

}  // namespace hexa_allocation
