#include <cmath>
#include <set>
#include <string>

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
