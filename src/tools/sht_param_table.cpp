// sht_param_table: prints the core's parameter table (sht::paramTable()) as tab-separated rows
//   name  type  min  max  default  stage  needs_reinit  description
// with every number at full precision (%.17g). scripts/gen_tracker_cfg.py turns it into
// cfg/Tracker.cfg and config/default.yaml; test_ros_config checks that both stay in step.
#include <cstdio>

#include "sht_tracker/params.hpp"

int main() {
  const sht::Params defaults;
  for (const sht::ParamInfo& info : sht::paramTable()) {
    const char* type = info.type == sht::ParamType::kBool  ? "bool"
                       : info.type == sht::ParamType::kInt ? "int"
                                                           : "double";
    std::printf("%s\t%s\t%.17g\t%.17g\t%.17g\t%s\t%d\t%s\n", info.name.c_str(), type,
                info.min_value, info.max_value, info.read(defaults), info.stage.c_str(),
                info.needs_reinit ? 1 : 0, info.description.c_str());
  }
  return 0;
}
