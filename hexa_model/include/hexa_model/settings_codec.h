// A table that maps a stage's dynamic_reconfigure fields to its settings struct, both ways.
//
// Every stage with live settings (hexa_control's Attitude, Rate and Position, hexa_allocation's
// Allocation and MotorController) writes its fields down once, as a SettingsCodec. The nodelets
// (through hexa_model/ros/config_codec.h), the library tools and the cfg round-trip tests all go
// through it. A field is addressed by its cfg name; its value is a double, a bool or a string
// (the three cfg types the stages use). String fields list their choices: anything else is
// refused.
//
// Header-only, pure C++17: no ROS here.
#pragma once

#include <cstdlib>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace hexa_model {

using SettingValue = std::variant<double, bool, std::string>;

// One cfg field: how to read it from the settings and how to write it into them.
template <class Settings>
struct SettingField {
  std::string name;
  SettingValue default_value;        // its kind (double/bool/string) and the library default
  std::vector<std::string> choices;  // string fields: the accepted values
  std::function<SettingValue(const Settings&)> get;
  std::function<void(Settings&, const SettingValue&)> set;  // value of the field's kind
};

inline const char* settingKindName(std::size_t index) {
  static const char* kNames[] = {"a number", "a boolean", "a string"};
  return index < 3 ? kNames[index] : "?";
}

// "1.5" / "true" as SettingsCodec::setFromText reads them, for messages.
inline std::string toText(const SettingValue& v) {
  if (const double* d = std::get_if<double>(&v)) {
    std::ostringstream os;
    os.precision(17);
    os << *d;
    return os.str();
  }
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  return std::get<std::string>(v);
}

template <class Settings>
class SettingsCodec {
 public:
  // Throws std::logic_error for a name defined twice.
  explicit SettingsCodec(std::vector<SettingField<Settings>> fields) : fields_(std::move(fields)) {
    for (std::size_t i = 0; i < fields_.size(); ++i) {
      if (!index_.emplace(fields_[i].name, i).second)
        throw std::logic_error("settings field '" + fields_[i].name + "' defined twice");
    }
  }

  const std::vector<SettingField<Settings>>& fields() const { return fields_; }

  // nullptr for a name that is not a field.
  const SettingField<Settings>* find(const std::string& name) const {
    const auto it = index_.find(name);
    return it == index_.end() ? nullptr : &fields_[it->second];
  }

  // Writes one field. Throws std::invalid_argument for an unknown name, a value of another kind
  // or a string outside the field's choices.
  void set(Settings& s, const std::string& name, const SettingValue& value) const {
    const SettingField<Settings>* f = find(name);
    if (!f) throw std::invalid_argument("unknown setting '" + name + "'");
    if (value.index() != f->default_value.index())
      throw std::invalid_argument(name + " must be " + settingKindName(f->default_value.index()) +
                                  ", not " + settingKindName(value.index()));
    if (!f->choices.empty()) {
      const std::string& text = std::get<std::string>(value);
      bool known = false;
      std::string list;
      for (const std::string& c : f->choices) {
        known = known || c == text;
        list += (list.empty() ? "" : ", ") + c;
      }
      if (!known)
        throw std::invalid_argument(name + " must be one of " + list + ", not '" + text + "'");
    }
    f->set(s, value);
  }

  // As set(), from text ("1.5", "true"/"false"/"1"/"0", or a choice).
  void setFromText(Settings& s, const std::string& name, const std::string& text) const {
    const SettingField<Settings>* f = find(name);
    if (!f) throw std::invalid_argument("unknown setting '" + name + "'");
    switch (f->default_value.index()) {
      case 0: {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0')
          throw std::invalid_argument(name + ": not a number: '" + text + "'");
        set(s, name, v);
        return;
      }
      case 1:
        if (text == "true" || text == "True" || text == "1") return set(s, name, true);
        if (text == "false" || text == "False" || text == "0") return set(s, name, false);
        throw std::invalid_argument(name + ": not a boolean: '" + text + "'");
      default:
        set(s, name, text);
    }
  }

  // Every field's value, by name.
  std::map<std::string, SettingValue> encode(const Settings& s) const {
    std::map<std::string, SettingValue> out;
    for (const auto& f : fields_) out.emplace(f.name, f.get(s));
    return out;
  }

  // `base` with every given field written (others unchanged). Throws as set().
  Settings decode(const std::map<std::string, SettingValue>& values, Settings base = {}) const {
    for (const auto& [name, value] : values) set(base, name, value);
    return base;
  }

 private:
  std::vector<SettingField<Settings>> fields_;
  std::map<std::string, std::size_t> index_;
};

// Builders of table entries. The default of each field is read from a default-constructed
// Settings, so the library's defaults are the table's.
namespace setting_fields {

// A field of type T (double or bool) read and written through one member reference:
// `ref` is a callable Settings& -> T&.
template <class T, class S, class Ref>
SettingField<S> member(const char* name, Ref ref) {
  SettingField<S> f;
  f.name = name;
  // Reading through the non-const reference only; nothing is written.
  f.get = [ref](const S& s) -> SettingValue { return ref(const_cast<S&>(s)); };
  f.set = [ref](S& s, const SettingValue& v) { ref(s) = std::get<T>(v); };
  f.default_value = f.get(S{});
  return f;
}

template <class S, class Ref>
SettingField<S> number(const char* name, Ref ref) {
  return member<double, S>(name, ref);
}

template <class S, class Ref>
SettingField<S> flag(const char* name, Ref ref) {
  return member<bool, S>(name, ref);
}

// A field with its own reader and writer (one cfg field feeding two gains, an enum, a limit
// whose "none" is 0 in the cfg, a choice among names).
template <class S, class Get, class Set>
SettingField<S> custom(const char* name, Get get, Set set,
                       const std::vector<std::string>& choices = {}) {
  SettingField<S> f;
  f.name = name;
  f.choices = choices;
  f.get = [get](const S& s) -> SettingValue { return get(s); };
  f.set = std::move(set);
  f.default_value = f.get(S{});
  return f;
}

}  // namespace setting_fields

}  // namespace hexa_model
