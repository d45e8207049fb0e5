#include "config_conversion.hpp"

#include <sstream>

#include <boost/any.hpp>

namespace sht_tracker {
namespace {

using Description = TrackerConfig::AbstractParamDescriptionConstPtr;

const Description* findDescription(const std::string& name) {
  for (const Description& d : TrackerConfig::__getParamDescriptions__()) {
    if (d->name == name) return &d;
  }
  return nullptr;
}

// The generated ParamDescription<T> holds the member pointer of its field.
template <typename T>
bool writeField(const Description& d, T value, TrackerConfig* config) {
  const auto typed = boost::dynamic_pointer_cast<const TrackerConfig::ParamDescription<T>>(d);
  if (!typed) return false;
  config->*(typed->field) = value;
  return true;
}

bool readValue(const Description& d, const TrackerConfig& config, sht::ParamType type,
               double* value) {
  boost::any any;
  d->getValue(config, any);
  try {
    switch (type) {
      case sht::ParamType::kBool:
        *value = boost::any_cast<bool>(any) ? 1.0 : 0.0;
        return true;
      case sht::ParamType::kInt:
        *value = boost::any_cast<int>(any);
        return true;
      case sht::ParamType::kDouble:
        *value = boost::any_cast<double>(any);
        return true;
    }
  } catch (const boost::bad_any_cast&) {
  }
  return false;
}

}  // namespace

uint32_t stageLevel(const std::string& stage) {
  // Must match STAGE_BITS of scripts/gen_tracker_cfg.py (test_ros_config checks every level).
  if (stage == "general") return 128;
  if (stage == "particle_filter") return 1;
  if (stage == "l2rls") return 2;
  if (stage == "global_search") return 4;
  if (stage == "superpixel") return 8;
  if (stage == "refinement") return 16;
  if (stage == "translation_filter") return 512;
  if (stage == "shape_filters") return 256;
  if (stage == "status") return 32;
  return 0;
}

bool configToParams(const TrackerConfig& config, sht::Params* params, std::string* error) {
  std::string missing;
  for (const sht::ParamInfo& info : sht::paramTable()) {
    const Description* d = findDescription(info.name);
    double value = 0.0;
    if (d == nullptr || !readValue(*d, config, info.type, &value)) {
      missing += (missing.empty() ? "" : ", ") + info.name;
      continue;
    }
    info.write(*params, value);
  }
  if (missing.empty()) return true;
  if (error)
    *error = "cfg/Tracker.cfg lacks (or has with another type) the core parameters " + missing +
             "; they keep their values (run scripts/gen_tracker_cfg.py)";
  return false;
}

bool paramsToConfig(const sht::Params& params, TrackerConfig* config, std::string* error) {
  std::string missing;
  for (const sht::ParamInfo& info : sht::paramTable()) {
    const Description* d = findDescription(info.name);
    const double v = info.read(params);
    bool ok = d != nullptr;
    if (ok) {
      switch (info.type) {
        case sht::ParamType::kBool:
          ok = writeField<bool>(*d, v != 0.0, config);
          break;
        case sht::ParamType::kInt:
          ok = writeField<int>(*d, static_cast<int>(v), config);
          break;
        case sht::ParamType::kDouble:
          ok = writeField<double>(*d, v, config);
          break;
      }
    }
    if (!ok) missing += (missing.empty() ? "" : ", ") + info.name;
  }
  if (missing.empty()) return true;
  if (error)
    *error = "cfg/Tracker.cfg lacks (or has with another type) the core parameters " + missing +
             " (run scripts/gen_tracker_cfg.py)";
  return false;
}

std::vector<std::string> changedParams(const sht::Params& a, const sht::Params& b) {
  std::vector<std::string> names;
  for (const sht::ParamInfo& info : sht::paramTable()) {
    if (info.read(a) != info.read(b)) names.push_back(info.name);
  }
  return names;
}

std::string describeChanges(const sht::Params& previous, const sht::Params& next) {
  std::ostringstream changed;
  for (const std::string& name : changedParams(previous, next)) {
    for (const sht::ParamInfo& info : sht::paramTable()) {
      if (info.name != name) continue;
      changed << " " << name << "=" << next.get(name)
              << (info.needs_reinit ? " (applies at the next init)" : "");
    }
  }
  return changed.str();
}

}  // namespace sht_tracker
