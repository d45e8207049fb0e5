// cfg/Tracker.cfg and config/default.yaml against the core's parameter table: every parameter
// present with the core's type, range, default, stage level and re-init flag; nothing extra; and
// the config <-> Params conversion the nodelet uses loses nothing.
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <boost/any.hpp>

#include "sht_tracker/TrackerConfig.h"
#include "sht_tracker/params.hpp"
#include "params_io.hpp"
#include "config_conversion.hpp"

namespace {

using sht::ParamInfo;
using sht::ParamType;
using sht_tracker::TrackerConfig;

const std::string kDefaultYaml = std::string(SHT_SOURCE_DIR) + "/config/default.yaml";

TrackerConfig::AbstractParamDescriptionConstPtr description(const std::string& name) {
  for (const auto& d : TrackerConfig::__getParamDescriptions__()) {
    if (d->name == name) return d;
  }
  return nullptr;
}

double valueOf(const TrackerConfig::AbstractParamDescriptionConstPtr& d, const TrackerConfig& c,
               ParamType type) {
  boost::any any;
  d->getValue(c, any);
  switch (type) {
    case ParamType::kBool:
      return boost::any_cast<bool>(any) ? 1.0 : 0.0;
    case ParamType::kInt:
      return boost::any_cast<int>(any);
    case ParamType::kDouble:
      return boost::any_cast<double>(any);
  }
  return 0.0;
}

const char* typeName(ParamType t) {
  return t == ParamType::kBool ? "bool" : t == ParamType::kInt ? "int" : "double";
}

TEST(TrackerCfg, HasEveryCoreParameterWithItsTypeRangeDefaultAndLevel) {
  const sht::Params defaults;
  for (const ParamInfo& info : sht::paramTable()) {
    SCOPED_TRACE(info.name);
    const auto d = description(info.name);
    ASSERT_TRUE(d != nullptr) << info.name << " is missing from cfg/Tracker.cfg; run "
                              << "scripts/gen_tracker_cfg.py";
    EXPECT_EQ(d->type, typeName(info.type));
    EXPECT_EQ(valueOf(d, TrackerConfig::__getDefault__(), info.type), info.read(defaults));
    if (info.type != ParamType::kBool) {
      EXPECT_EQ(valueOf(d, TrackerConfig::__getMin__(), info.type), info.min_value);
      EXPECT_EQ(valueOf(d, TrackerConfig::__getMax__(), info.type), info.max_value);
    }
    const uint32_t stage = sht_tracker::stageLevel(info.stage);
    EXPECT_NE(stage, 0u) << "stage " << info.stage << " has no level bit";
    EXPECT_EQ(d->level, stage | (info.needs_reinit ? sht_tracker::kReinitLevel : 0u));
    EXPECT_EQ(d->description.rfind(info.description, 0), 0u) << d->description;
    EXPECT_EQ(d->description.find("applies at the next init") != std::string::npos,
              info.needs_reinit);
  }
}

TEST(TrackerCfg, HasNoParameterTheCoreLacks) {
  std::set<std::string> names;
  for (const ParamInfo& info : sht::paramTable()) names.insert(info.name);
  for (const auto& d : TrackerConfig::__getParamDescriptions__()) {
    EXPECT_TRUE(names.count(d->name)) << d->name << " is in cfg/Tracker.cfg but not in the core";
  }
  EXPECT_EQ(TrackerConfig::__getParamDescriptions__().size(), sht::paramTable().size());
}

TEST(DefaultYaml, ListsEveryParameterOnceWithTheCoreDefault) {
  const YAML::Node root = YAML::LoadFile(kDefaultYaml);
  ASSERT_TRUE(root.IsMap());
  std::set<std::string> keys;
  for (const auto& kv : root) {
    const std::string name = kv.first.as<std::string>();
    EXPECT_TRUE(keys.insert(name).second) << name << " appears twice";
    // Each value must give the default when applied alone (to a set where it differs if wrong).
    sht::Params p;
    std::string error;
    ASSERT_TRUE(p.set(name, kv.second.as<std::string>(), &error)) << error;
    EXPECT_EQ(p.get(name), sht::Params().get(name)) << name << " drifted from the core default";
  }
  for (const ParamInfo& info : sht::paramTable()) {
    EXPECT_TRUE(keys.count(info.name)) << info.name << " is missing from config/default.yaml";
  }
  EXPECT_EQ(keys.size(), sht::paramTable().size());
  // And the file loads as the tools load it.
  sht::Params loaded;
  std::string error;
  ASSERT_TRUE(sht::loadParamsYaml(kDefaultYaml, &loaded, &error)) << error;
  EXPECT_TRUE(loaded.valid());
}

TEST(ConfigConversion, RoundTripsEveryParameter) {
  // A set where every value differs from the default but stays valid: bools flipped, numbers at
  // a quarter of their range (keeps tau_low < tau_weight < tau_high after the fix-up below).
  sht::Params changed;
  for (const ParamInfo& info : sht::paramTable()) {
    const double d = info.read(changed);
    double v = info.type == ParamType::kBool
                   ? (d != 0.0 ? 0.0 : 1.0)
                   : info.min_value + 0.25 * (info.max_value - info.min_value);
    info.write(changed, v);
    if (info.read(changed) == d) info.write(changed, info.max_value);  // e.g. an int range 0..1
  }
  changed.template_size = 20;
  changed.tau_low = 0.2;
  changed.tau_weight = 0.4;
  changed.tau_high = 0.7;
  changed.lost_threshold = 0.1;
  changed.low_confidence_threshold = 0.3;
  changed.occlusion_ratio_add = 0.2;
  changed.occlusion_ratio_skip = 0.7;
  changed.scale_filter_cell = 8;      // 2, 4, 8 or 16 (default 4)
  changed.scale_filter_scales = 17;   // odd (default 33)
  ASSERT_TRUE(changed.valid());

  TrackerConfig config = TrackerConfig::__getDefault__();
  std::string error;
  ASSERT_TRUE(sht_tracker::paramsToConfig(changed, &config, &error)) << error;
  sht::Params back;
  ASSERT_TRUE(sht_tracker::configToParams(config, &back, &error)) << error;
  EXPECT_TRUE(sht_tracker::changedParams(changed, back).empty());
  // The test is only as strong as the set: every value must differ from the default.
  for (const ParamInfo& info : sht::paramTable()) {
    EXPECT_NE(info.read(changed), info.read(sht::Params())) << info.name;
  }
}

TEST(ConfigConversion, DefaultConfigGivesDefaultParams) {
  sht::Params p;
  p.num_particles = 11;  // must be overwritten
  std::string error;
  ASSERT_TRUE(sht_tracker::configToParams(TrackerConfig::__getDefault__(), &p, &error)) << error;
  EXPECT_TRUE(sht_tracker::changedParams(p, sht::Params()).empty());
}

}  // namespace
