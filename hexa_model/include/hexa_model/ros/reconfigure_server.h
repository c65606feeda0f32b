// A dynamic_reconfigure server that refuses non-finite numbers before anything else sees them.
//
// dynamic_reconfigure::Server clamps every request into the cfg's [min, max] before it calls the
// node back: +/-Inf arrives as max/min (accepted silently) and NaN, which compares false with
// both bounds, arrives as NaN. This server speaks the same protocol (services and topics under
// the node's private namespace, so `dynparam`, the Python client and rqt see no difference) and
// differs in one rule: a request with a non-finite double is refused whole. The previous values
// stay in force, the response and `parameter_updates` carry them, and the refusal is logged
// with the field's name and counted (refused()). Start-up parameters are checked the same way
// and a non-finite one throws std::invalid_argument (the node must not start on it); one outside
// the cfg bounds is clamped, as dynamic_reconfigure does, with a warning naming it.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>

#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/ConfigDescription.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <ros/ros.h>
#include <boost/thread/recursive_mutex.hpp>

namespace hexa_model {

// The first double of `config` that is not finite, or nullptr.
inline const dynamic_reconfigure::DoubleParameter* firstNonFinite(
    const dynamic_reconfigure::Config& config) {
  for (const auto& d : config.doubles) {
    if (!std::isfinite(d.value)) return &d;
  }
  return nullptr;
}

template <class ConfigType>
class ReconfigureServer {
 public:
  using Callback = std::function<void(ConfigType&, uint32_t level)>;

  // `mutex` is held around every callback (the node's reconfigure mutex). `who` prefixes logs.
  ReconfigureServer(boost::recursive_mutex& mutex, const ros::NodeHandle& nh, std::string who)
      : nh_(nh), mutex_(mutex), who_(std::move(who)) {
    boost::recursive_mutex::scoped_lock lock(mutex_);
    ConfigType initial = ConfigType::__getDefault__();
    initial.__fromServer__(nh_);
    dynamic_reconfigure::Config raw;
    initial.__toMessage__(raw);
    if (const auto* bad = firstNonFinite(raw)) {
      const std::string why = who_ + ": parameter " + nh_.resolveName(bad->name) + " = " +
                              std::to_string(bad->value) + " is not finite";
      ROS_FATAL("%s", why.c_str());  // the load fails: every caller's message is this one
      throw std::invalid_argument(why);
    }
    initial.__clamp__();
    // A start-up value outside the cfg bounds is used clamped, as dynamic_reconfigure does;
    // say so, with the parameter's name, rather than change it silently.
    dynamic_reconfigure::Config clamped;
    initial.__toMessage__(clamped);
    for (std::size_t i = 0; i < raw.doubles.size() && i < clamped.doubles.size(); ++i) {
      if (raw.doubles[i].value != clamped.doubles[i].value)
        ROS_WARN("%s: parameter %s = %g is outside its bounds (cfg): using %g", who_.c_str(),
                 nh_.resolveName(raw.doubles[i].name).c_str(), raw.doubles[i].value,
                 clamped.doubles[i].value);
    }
    descriptions_ = nh_.advertise<dynamic_reconfigure::ConfigDescription>("parameter_descriptions",
                                                                          1, /*latch=*/true);
    descriptions_.publish(describe());
    updates_ = nh_.advertise<dynamic_reconfigure::Config>("parameter_updates", 1, true);
    store(initial);
    service_ = nh_.advertiseService("set_parameters", &ReconfigureServer::onSet, this);
  }

  // Calls `callback` at once with the start-up values (every level bit set), then on every
  // accepted request. The callback may change the config (e.g. put back refused values); what it
  // leaves is what is published and answered.
  void setCallback(Callback callback) {
    boost::recursive_mutex::scoped_lock lock(mutex_);
    callback_ = std::move(callback);
    ConfigType config = config_;
    call(config, ~0u);
    store(config);
  }

  // The values in force: before setCallback, the checked start-up values (the parameter
  // server's, clamped to the cfg bounds), so a node can build its stage from them and fail its
  // load on a bad one before any callback runs.
  ConfigType current() const {
    boost::recursive_mutex::scoped_lock lock(mutex_);
    return config_;
  }

  std::uint64_t refused() const {
    boost::recursive_mutex::scoped_lock lock(mutex_);
    return refused_;
  }

 private:
  static dynamic_reconfigure::ConfigDescription describe() {
    dynamic_reconfigure::ConfigDescription d = ConfigType::__getDescriptionMessage__();
    const auto params = ConfigType::__getParamDescriptions__();
    const auto groups = ConfigType::__getGroupDescriptions__();
    ConfigType::__getMax__().__toMessage__(d.max, params, groups);
    ConfigType::__getMin__().__toMessage__(d.min, params, groups);
    ConfigType::__getDefault__().__toMessage__(d.dflt, params, groups);
    return d;
  }

  bool onSet(dynamic_reconfigure::Reconfigure::Request& req,
             dynamic_reconfigure::Reconfigure::Response& rsp) {
    boost::recursive_mutex::scoped_lock lock(mutex_);
    if (const auto* bad = firstNonFinite(req.config)) {
      ++refused_;
      ROS_ERROR(
          "%s: reconfigure refused, previous values stay in force: %s = %f is not finite "
          "(%lu refused so far)",
          who_.c_str(), bad->name.c_str(), bad->value, static_cast<unsigned long>(refused_));
      store(config_);  // clients waiting for an update see the values in force
      config_.__toMessage__(rsp.config);
      return true;
    }
    ConfigType config = config_;
    config.__fromMessage__(req.config);
    config.__clamp__();
    call(config, config_.__level__(config));
    store(config);
    config_.__toMessage__(rsp.config);
    return true;
  }

  void call(ConfigType& config, uint32_t level) {
    if (!callback_) return;
    try {
      callback_(config, level);
    } catch (const std::exception& e) {
      ROS_ERROR("%s: reconfigure callback failed: %s", who_.c_str(), e.what());
    }
  }

  void store(const ConfigType& config) {
    config_ = config;
    config_.__toServer__(nh_);
    dynamic_reconfigure::Config msg;
    config_.__toMessage__(msg);
    updates_.publish(msg);
  }

  ros::NodeHandle nh_;
  boost::recursive_mutex& mutex_;
  std::string who_;
  Callback callback_;
  ConfigType config_;
  std::uint64_t refused_ = 0;
  ros::Publisher descriptions_, updates_;
  ros::ServiceServer service_;
};

}  // namespace hexa_model
