// Live settings of a controller stage: the dynamic_reconfigure server, validation of a whole new
// set, and its hand-over to the compute path (the pattern of ros_controllers' RealtimeBuffer:
// realtime_tools is not packaged in Debian 12). Shared by the Attitude, Rate and Position nodelets.
//
//   - The server (hexa_model::ReconfigureServer: dynamic_reconfigure's protocol, non-finite
//     numbers refused) is built on the nodelet's private handle with its own recursive mutex; it
//     reads every field from the parameter server at start (what launch files set), clamps it to
//     the .cfg bounds and calls back at once.
//   - The callback decodes the Config through the stage's table (hexa_model/ros/config_codec.h),
//     lets the stage complete it (`resolve`: airframe-dependent values) and check it
//     (`validate`: throws). A refused set leaves the previous one in force and `dynparam get`
//     shows that one.
//   - An accepted set waits in pending() (guarded by the stage's compute mutex) until the next
//     step applies it, so a step never sees half a set.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include <ros/ros.h>
#include <boost/thread/recursive_mutex.hpp>

#include "hexa_control/settings.h"
#include "hexa_model/ros/config_codec.h"
#include "hexa_model/ros/reconfigure_server.h"

namespace hexa_control {

template <class Config, class Settings>
class LiveSettings {
 public:
  struct Hooks {
    std::function<Settings(Settings)> resolve;      // fills values that are not cfg fields
    std::function<void(const Settings&)> validate;  // throws std::invalid_argument
    // Optional: carries what a not yet applied set must keep into its successor (a one-shot
    // button pressed just before another change).
    std::function<void(const Settings& pending, Settings& next)> keep_from_pending;
    // Optional: what the server reports for an accepted set (a button reads back false).
    std::function<Settings(Settings)> as_reported;
  };

  // Starts the server. `who` names the stage in messages. Returns the start-up settings, which
  // the caller applies itself (nothing to fade from); throws std::invalid_argument when they are
  // refused (the reason was logged).
  Settings start(ros::NodeHandle& pnh, const SettingsCodec<Settings>& codec, std::string who,
                 Hooks hooks, std::mutex& compute_mutex) {
    codec_ = &codec;
    who_ = std::move(who);
    hooks_ = std::move(hooks);
    compute_mutex_ = &compute_mutex;
    // Throws (logged) on a non-finite start-up parameter: the load fails.
    server_ =
        std::make_shared<hexa_model::ReconfigureServer<Config>>(reconfigure_mutex_, pnh, who_);
    server_->setCallback([this](Config& c, uint32_t) { onReconfigure(c); });
    if (!in_force_) {
      ROS_FATAL("%s: the initial parameters were refused (see the error above)", who_.c_str());
      throw std::invalid_argument(who_ + ": invalid initial parameters");
    }
    std::lock_guard<std::mutex> lock(compute_mutex);
    Settings initial = *pending_;
    pending_.reset();
    return initial;
  }

  // The set accepted since the last step, if any. Only under the compute mutex.
  std::optional<Settings>& pending() { return pending_; }

 private:
  void onReconfigure(Config& config) {
    Settings s;
    try {
      s = hooks_.resolve(settingsFromConfig(config, *codec_));
      hooks_.validate(s);
    } catch (const std::exception& e) {
      ROS_ERROR("%s: reconfigure refused, previous values stay in force: %s", who_.c_str(),
                e.what());
      if (in_force_) configFromSettings(*in_force_, *codec_, config);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(*compute_mutex_);
      if (pending_ && hooks_.keep_from_pending) hooks_.keep_from_pending(*pending_, s);
      pending_ = s;
    }
    in_force_ = hooks_.as_reported ? hooks_.as_reported(s) : s;
    configFromSettings(*in_force_, *codec_, config);
  }

  const SettingsCodec<Settings>* codec_ = nullptr;
  std::string who_;
  Hooks hooks_;
  std::mutex* compute_mutex_ = nullptr;
  std::optional<Settings> pending_;   // guarded by *compute_mutex_
  std::optional<Settings> in_force_;  // what the server reports (reconfigure thread only)
  boost::recursive_mutex reconfigure_mutex_;
  std::shared_ptr<hexa_model::ReconfigureServer<Config>> server_;
};

}  // namespace hexa_control
