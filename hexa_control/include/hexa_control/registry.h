// The one place that maps a controller name (the `controller` field of cfg/Attitude.cfg and
// cfg/Rate.cfg) to its class. Adding a controller: its library class (implementing
// controller.h), its tests, one entry in src/lib/registry.cpp, its gains in settings.h and its
// cfg fields with their lines in src/lib/settings.cpp (README "Adding a controller").
//
// Pure C++17 + Eigen: no ROS here.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "hexa_control/controller.h"
#include "hexa_control/rate_di.h"
#include "hexa_control/settings.h"

namespace hexa_control {

// Registered names, in registration order ("di" first: the default).
const std::vector<std::string>& attitudeControllerNames();
const std::vector<std::string>& rateControllerNames();

// The attitude law that goes with the chain's `controller` (sim.launch): the same name, or "di"
// for a rate-only law (indi: the DI attitude loop of eqs. 12-17 above it). Throws
// std::invalid_argument for a name neither stage knows.
std::string attitudeControllerFor(const std::string& controller);

// A new controller with the gains of `s`. Throws std::invalid_argument for an unknown name or
// gains its class refuses.
std::unique_ptr<AttitudeController> makeAttitudeController(const std::string& name,
                                                           const AttitudeSettings& s);
std::unique_ptr<RateController> makeRateController(const std::string& name, const RateModel& model,
                                                   const RateSettings& s);

// Gives an existing controller (made by the functions above) the gains of `s`; its memory
// (integrals, adaptive vector, filters) is kept. Throws as the class's setGains.
void configureAttitudeController(AttitudeController& c, const AttitudeSettings& s);
void configureRateController(RateController& c, const RateSettings& s);

// Clears the adaptive memory of a controller that has one (the `reset_adaptive` button).
void resetRateAdaptation(RateController& c);

// One controller of each registered name, each keeping its own memory while another is active
// (a controller that becomes active again resumes its integrals / adaptive vector and restarts
// its derivative memory: README "Live tuning"). Copyable (deep copy): the bumpless transfer
// evaluates the old set once more on the step of a change.
template <class Controller>
class ControllerSet {
 public:
  explicit ControllerSet(std::vector<std::unique_ptr<Controller>> all) : all_(std::move(all)) {}
  ControllerSet(const ControllerSet& other) { *this = other; }
  ControllerSet& operator=(const ControllerSet& other) {
    if (this == &other) return *this;
    all_.clear();
    for (const auto& c : other.all_) all_.push_back(c->clone());
    active_ = other.active_;
    restart_ = other.restart_;
    return *this;
  }
  ControllerSet(ControllerSet&&) noexcept = default;
  ControllerSet& operator=(ControllerSet&&) noexcept = default;

  // Makes `name` the active controller; when it changes, the next takeRestart() is true.
  // Throws std::invalid_argument for a name not in the set.
  void select(const std::string& name) {
    for (std::size_t i = 0; i < all_.size(); ++i) {
      if (all_[i]->name() != name) continue;
      if (i != active_) restart_ = true;
      active_ = i;
      return;
    }
    throw std::invalid_argument("no controller named '" + name + "'");
  }
  Controller& active() { return *all_[active_]; }
  const Controller& active() const { return *all_[active_]; }
  // True once after the active controller changed (its derivative memory must restart).
  bool takeRestart() {
    const bool r = restart_;
    restart_ = false;
    return r;
  }
  // Every controller, active or not.
  const std::vector<std::unique_ptr<Controller>>& all() const { return all_; }

 private:
  std::vector<std::unique_ptr<Controller>> all_;
  std::size_t active_ = 0;
  bool restart_ = false;
};

// One of each registered controller with the gains of `s`, `s.controller` active.
ControllerSet<AttitudeController> makeAttitudeControllerSet(const AttitudeSettings& s);
ControllerSet<RateController> makeRateControllerSet(const RateModel& model, const RateSettings& s);

}  // namespace hexa_control
