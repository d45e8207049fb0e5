#include "params_io.hpp"

#include <yaml-cpp/yaml.h>

namespace sht {

bool loadParamsYaml(const std::string& path, Params* params, std::string* error) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const std::exception& e) {
    if (error) *error = "cannot read parameter file '" + path + "': " + e.what();
    return false;
  }
  if (root.IsNull()) return true;  // empty file: nothing to change
  if (!root.IsMap()) {
    if (error) *error = "parameter file '" + path + "' is not a map of name: value";
    return false;
  }
  for (const auto& kv : root) {
    const std::string name = kv.first.as<std::string>();
    if (!kv.second.IsScalar()) {
      if (error) *error = path + ": value of '" + name + "' is not a scalar";
      return false;
    }
    std::string err;
    if (!params->set(name, kv.second.as<std::string>(), &err)) {
      if (error) *error = path + ": " + err;
      return false;
    }
  }
  return true;
}

bool applyAssignment(const std::string& assignment, Params* params, std::string* error) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    if (error) *error = "'" + assignment + "' is not name=value";
    return false;
  }
  return params->set(assignment.substr(0, eq), assignment.substr(eq + 1), error);
}

}  // namespace sht
