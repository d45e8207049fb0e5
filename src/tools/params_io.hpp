// Loading parameters from a flat YAML map (name: value), shared by the tools and the node.
#pragma once

#include <string>

#include "sht_tracker/params.hpp"

namespace sht {

/// Applies every "name: value" of a YAML file to *params. False and *error on an unreadable
/// file, an unknown name or a bad value; validation is left to the caller.
bool loadParamsYaml(const std::string& path, Params* params, std::string* error);

/// Applies "name=value".
bool applyAssignment(const std::string& assignment, Params* params, std::string* error);

}  // namespace sht
