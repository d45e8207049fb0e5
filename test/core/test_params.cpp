#include <cmath>
#include <functional>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "sht_tracker/params.hpp"
#include "params_io.hpp"

TEST(Params, DefaultsAreValid) {
  const sht::Params p;
  const auto errors = p.validate();
  EXPECT_TRUE(errors.empty()) << (errors.empty() ? "" : errors.front());
}

TEST(Params, RejectsNanZeroAndOutOfRange) {
  sht::Params p;
  p.lambda = std::nan("");
  p.num_particles = 0;
  p.forgetting_factor = 1.5;
  const auto errors = p.validate();
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_NE(errors[0].find("num_particles = 0"), std::string::npos) << errors[0];
  EXPECT_NE(errors[0].find("[10, 5000]"), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find("forgetting_factor = 1.5"), std::string::npos) << errors[1];
  EXPECT_NE(errors[2].find("lambda = nan"), std::string::npos) << errors[2];
}

TEST(Params, RejectsInconsistentThresholds) {
  sht::Params p;
  p.tau_weight = 0.9;
  ASSERT_FALSE(p.valid());
  EXPECT_NE(p.validate()[0].find("tau_low < tau_weight < tau_high"), std::string::npos);
  sht::Params q;
  q.template_size = 33;
  ASSERT_FALSE(q.valid());
}

TEST(Params, SetByNameParsesAndRefuses) {
  sht::Params p;
  std::string err;
  EXPECT_TRUE(p.set("num_particles", "300", &err));
  EXPECT_EQ(p.num_particles, 300);
  EXPECT_TRUE(p.set("use_refinement", "false", &err));
  EXPECT_FALSE(p.use_refinement);
  EXPECT_EQ(p.get("use_refinement"), "false");
  EXPECT_FALSE(p.set("num_particles", "3.5", &err));
  EXPECT_NE(err.find("whole number"), std::string::npos);
  EXPECT_FALSE(p.set("no_such_param", "1", &err));
  EXPECT_NE(err.find("unknown parameter"), std::string::npos);
  EXPECT_FALSE(p.set("lambda", "abc", &err));
  EXPECT_TRUE(p.set("lambda", "nan", &err));  // parses, then validation refuses it
  EXPECT_FALSE(p.valid());
  EXPECT_FALSE(p.set("use_global_search", "maybe", &err));
}

TEST(Params, TableCoversEveryFieldOnce) {
  std::set<std::string> names;
  for (const auto& info : sht::paramTable()) {
    EXPECT_TRUE(names.insert(info.name).second) << "duplicate " << info.name;
    EXPECT_LE(info.min_value, info.max_value) << info.name;
    const sht::Params p;
    const double v = info.read(p);
    EXPECT_GE(v, info.min_value) << info.name;
    EXPECT_LE(v, info.max_value) << info.name;
  }
  EXPECT_GE(names.size(), 40u);
}

namespace {
template <typename T>
sht::ParamType typeOf() {
  return std::is_same<T, bool>::value  ? sht::ParamType::kBool
         : std::is_same<T, int>::value ? sht::ParamType::kInt
                                       : sht::ParamType::kDouble;
}
}  // namespace

// The struct and the table both come from params.def: each row, in the list's order, carries the
// entry's name, type, range, stage, flag and description, reads the member's default, and
// writes that member and no other; and there is one row per entry.
TEST(Params, TableAndStructFollowParamsDef) {
  const std::vector<sht::ParamInfo>& table = sht::paramTable();
  const std::set<std::string> stages = {"general",       "particle_filter",    "l2rls",
                                        "global_search", "superpixel",         "refinement",
                                        "translation_filter", "shape_filters", "status"};
  const sht::Params defaults;
  constexpr bool live = false;
  constexpr bool reinit = true;
  size_t i = 0;
  auto check = [&](const sht::ParamInfo& info, const char* name, sht::ParamType type,
                   double list_default, double member_default, double lo, double hi,
                   const char* stage, bool needs_reinit, const char* description,
                   const std::function<double(const sht::Params&)>& member) {
    SCOPED_TRACE(name);
    EXPECT_EQ(info.name, name);
    EXPECT_TRUE(info.type == type);
    EXPECT_EQ(member_default, list_default);
    EXPECT_EQ(info.read(defaults), member_default);
    EXPECT_EQ(info.min_value, lo);
    EXPECT_EQ(info.max_value, hi);
    EXPECT_EQ(info.stage, stage);
    EXPECT_TRUE(stages.count(info.stage)) << "stage " << info.stage;
    EXPECT_EQ(info.needs_reinit, needs_reinit);
    EXPECT_EQ(info.description, description);
    // A value in range other than the default, written through the row: only this member moves.
    const double d = info.read(defaults);
    const double probe = type == sht::ParamType::kBool ? (d != 0.0 ? 0.0 : 1.0)
                         : d != hi                      ? hi
                                                        : lo;
    sht::Params p;
    info.write(p, probe);
    EXPECT_EQ(member(p), probe);
    EXPECT_EQ(info.read(p), probe);
    for (const sht::ParamInfo& other : table) {
      if (other.name != info.name) {
        EXPECT_EQ(other.read(p), other.read(defaults)) << "writing " << name << " moved "
                                                       << other.name;
      }
    }
  };
#define SHT_PARAM(type, name, default_value, min, max, stage, flag, description)              \
  ASSERT_LT(i, table.size()) << #name;                                                        \
  check(table[i++], #name, typeOf<type>(),                                                    \
        static_cast<double>(static_cast<type>(default_value)),                                \
        static_cast<double>(defaults.name), min, max, #stage, flag, description,              \
        [](const sht::Params& q) { return static_cast<double>(q.name); });                   \
  static_assert(std::is_same<decltype(sht::Params::name), type>::value, #name);
  using sht::SuperpixelMode;
#include "sht_tracker/params.def"
#undef SHT_PARAM
  EXPECT_EQ(i, table.size());
  std::set<std::string> names;
  for (const sht::ParamInfo& info : table) names.insert(info.name);
  EXPECT_EQ(names.size(), table.size());
}

TEST(Params, ThreadsIsLiveAndDefaultsToOne) {
  EXPECT_EQ(sht::Params().threads, 1);
  sht::Params p;
  std::string err;
  EXPECT_TRUE(p.set("threads", "16", &err)) << err;
  EXPECT_TRUE(p.valid());
  EXPECT_FALSE(p.set("threads", "17", &err));
  EXPECT_FALSE(p.set("threads", "0", &err));
  for (const sht::ParamInfo& info : sht::paramTable()) {
    if (info.name == "threads") {
      EXPECT_FALSE(info.needs_reinit);
    }
  }
}

// The benchmark's seed entries (config/seeds/*.yaml) restate their configuration with another
// seed: every other value must be the configuration's (a setting added to one file only would
// otherwise make seeds 2 and 3 measure something else).
TEST(Params, SeedConfigurationsDifferFromTheirBaseOnlyInTheSeed) {
  const std::string dir = SHT_CONFIG_DIR;
  const struct {
    const char* seeded;
    const char* base;  // empty: the defaults
  } pairs[] = {{"sht_seed2", ""},
               {"sht_seed3", ""},
               {"sht_seed4", ""},
               {"sht_seed5", ""},
               {"notf_seed2", "ablation_notf"},
               {"notf_seed3", "ablation_notf"},
               {"l2rls_seed2", "l2rls_only"},
               {"l2rls_seed3", "l2rls_only"},
               {"global_only_seed2", "global_search_only"},
               {"global_only_seed3", "global_search_only"}};
  for (const auto& pair : pairs) {
    sht::Params seeded, base;
    std::string error;
    ASSERT_TRUE(sht::loadParamsYaml(dir + "/seeds/" + pair.seeded + ".yaml", &seeded, &error))
        << error;
    if (*pair.base) {
      ASSERT_TRUE(sht::loadParamsYaml(dir + "/" + pair.base + ".yaml", &base, &error)) << error;
    }
    EXPECT_NE(seeded.seed, base.seed) << pair.seeded;
    for (const sht::ParamInfo& info : sht::paramTable()) {
      if (info.name == "seed") continue;
      EXPECT_EQ(info.read(seeded), info.read(base)) << pair.seeded << ": " << info.name;
    }
  }
}
