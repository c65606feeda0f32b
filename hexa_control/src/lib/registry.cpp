#include "hexa_control/registry.h"

#include <functional>
#include <stdexcept>

#include "hexa_control/attitude_di.h"
#include "hexa_control/euler_pid.h"
#include "hexa_control/rate_indi.h"

namespace hexa_control {

namespace {

struct AttitudeEntry {
  std::string name;
  std::function<std::unique_ptr<AttitudeController>(const AttitudeSettings&)> make;
  std::function<void(AttitudeController&, const AttitudeSettings&)> configure;
};

struct RateEntry {
  std::string name;
  std::function<std::unique_ptr<RateController>(const RateModel&, const RateSettings&)> make;
  std::function<void(RateController&, const RateSettings&)> configure;
};

// The registry: one entry per controller.
const std::vector<AttitudeEntry>& attitudeEntries() {
  static const std::vector<AttitudeEntry> entries = {
      {"di", [](const AttitudeSettings& s) { return std::make_unique<AttitudeDi>(s.di); },
       [](AttitudeController& c, const AttitudeSettings& s) {
         dynamic_cast<AttitudeDi&>(c).setGains(s.di);
       }},
      {"pid", [](const AttitudeSettings& s) { return std::make_unique<EulerPidAttitude>(s.pid); },
       [](AttitudeController& c, const AttitudeSettings& s) {
         dynamic_cast<EulerPidAttitude&>(c).setGains(s.pid);
       }},
  };
  return entries;
}

// K_d >= 1 without a derivative filter makes the discrete DI loop unstable (rate_di.h).
void checkRateDiGains(const RateDiGains& g) {
  for (int i = 0; i < 3; ++i) {
    if (g.kd(i) >= 1.0 && g.derivative_filter_time_constant <= 0.0)
      throw std::invalid_argument(
          "K_d >= 1 needs derivative_filter > 0 (the discrete loop is unstable, rate_di.h)");
  }
}

// The DI gains with what the stage sets: no yaw lag in the reference model while the stage
// inverts the rotors' reaction torque.
RateDiGains diGainsOf(const RateSettings& s) {
  RateDiGains g = s.di;
  g.reference_yaw_lag = !s.rotor_dynamics;
  return g;
}

const std::vector<RateEntry>& rateEntries() {
  static const std::vector<RateEntry> entries = {
      {"di",
       [](const RateModel& m, const RateSettings& s) {
         checkRateDiGains(s.di);
         return std::make_unique<RateDi>(m, diGainsOf(s));
       },
       [](RateController& c, const RateSettings& s) {
         checkRateDiGains(s.di);
         dynamic_cast<RateDi&>(c).setGains(diGainsOf(s));
       }},
      {"pid",
       [](const RateModel&, const RateSettings& s) { return std::make_unique<RatePid>(s.pid); },
       [](RateController& c, const RateSettings& s) { dynamic_cast<RatePid&>(c).setGains(s.pid); }},
      {"indi",
       [](const RateModel& m, const RateSettings& s) {
         return std::make_unique<RateIndi>(m, s.indi);
       },
       [](RateController& c, const RateSettings& s) {
         dynamic_cast<RateIndi&>(c).setGains(s.indi);
       }},
  };
  return entries;
}

template <class Entry>
const Entry& entry(const std::vector<Entry>& entries, const std::string& name, const char* stage) {
  for (const Entry& e : entries)
    if (e.name == name) return e;
  std::string list;
  for (const Entry& e : entries) list += (list.empty() ? "" : ", ") + e.name;
  throw std::invalid_argument(std::string(stage) + " controller must be one of " + list +
                              ", not '" + name + "'");
}

template <class Entry>
std::vector<std::string> names(const std::vector<Entry>& entries) {
  std::vector<std::string> out;
  out.reserve(entries.size());
  for (const Entry& e : entries) out.push_back(e.name);
  return out;
}

}  // namespace

const std::vector<std::string>& attitudeControllerNames() {
  static const std::vector<std::string> n = names(attitudeEntries());
  return n;
}

const std::vector<std::string>& rateControllerNames() {
  static const std::vector<std::string> n = names(rateEntries());
  return n;
}

std::string attitudeControllerFor(const std::string& controller) {
  for (const std::string& n : attitudeControllerNames())
    if (n == controller) return controller;
  for (const std::string& n : rateControllerNames())
    if (n == controller) return "di";
  std::string list;
  for (const std::string& n : rateControllerNames()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("controller must be one of " + list + ", not '" + controller + "'");
}

std::unique_ptr<AttitudeController> makeAttitudeController(const std::string& name,
                                                           const AttitudeSettings& s) {
  return entry(attitudeEntries(), name, "attitude").make(s);
}

std::unique_ptr<RateController> makeRateController(const std::string& name, const RateModel& model,
                                                   const RateSettings& s) {
  return entry(rateEntries(), name, "rate").make(model, s);
}

void configureAttitudeController(AttitudeController& c, const AttitudeSettings& s) {
  entry(attitudeEntries(), c.name(), "attitude").configure(c, s);
}

void configureRateController(RateController& c, const RateSettings& s) {
  entry(rateEntries(), c.name(), "rate").configure(c, s);
}

void resetRateAdaptation(RateController& c) {
  if (auto* di = dynamic_cast<RateDi*>(&c)) di->resetAdaptation();
}

ControllerSet<AttitudeController> makeAttitudeControllerSet(const AttitudeSettings& s) {
  std::vector<std::unique_ptr<AttitudeController>> all;
  all.reserve(attitudeEntries().size());
  for (const AttitudeEntry& e : attitudeEntries()) all.push_back(e.make(s));
  ControllerSet<AttitudeController> set(std::move(all));
  set.select(s.controller);
  set.takeRestart();  // nothing to restart at construction
  return set;
}

ControllerSet<RateController> makeRateControllerSet(const RateModel& model, const RateSettings& s) {
  std::vector<std::unique_ptr<RateController>> all;
  all.reserve(rateEntries().size());
  for (const RateEntry& e : rateEntries()) all.push_back(e.make(model, s));
  ControllerSet<RateController> set(std::move(all));
  set.select(s.controller);
  set.takeRestart();
  return set;
}

}  // namespace hexa_control
