// dynamic_reconfigure TrackerConfig <-> core sht::Params. The conversion goes through the
// parameter table by name, so a parameter added to the core needs no code here; test_ros_config
// fails if cfg/Tracker.cfg lacks one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sht_tracker/TrackerConfig.h"
#include "sht_tracker/params.hpp"

namespace sht_tracker {

/// Level bit of a paramTable() stage in cfg/Tracker.cfg (0 for an unknown stage).
uint32_t stageLevel(const std::string& stage);
/// Level bit that marks values applying at the next init only (paramTable's needs_reinit).
constexpr uint32_t kReinitLevel = 64;

/// Copies every table parameter from the config into `params`. A table parameter the config
/// lacks (or has with another type) keeps its value in `params`; the result is then false and
/// *error names them all.
bool configToParams(const TrackerConfig& config, sht::Params* params, std::string* error);
/// Copies every table parameter from `params` into the config; false and *error as above.
bool paramsToConfig(const sht::Params& params, TrackerConfig* config, std::string* error);

/// Names of the table parameters whose values differ between `a` and `b`.
std::vector<std::string> changedParams(const sht::Params& a, const sht::Params& b);

/// The changes from `previous` to `next` as logged: " name=value" for each, with
/// " (applies at the next init)" after those that wait for one; empty when none.
std::string describeChanges(const sht::Params& previous, const sht::Params& next);

}  // namespace sht_tracker
