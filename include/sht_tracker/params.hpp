// Every parameter of the SHT tracker, with the paper's defaults, a name table for
// command lines / YAML / dynamic_reconfigure, and validation that names the value and its limit.
// The parameters themselves are declared once, in params.def.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace sht {

/// How superpixel HSV matching segments the Ns candidate patches.
enum class SuperpixelMode : int {
  kPerPatch = 0,  ///< SLIC on each candidate's warped colour patch (the paper's way).
  kUnion = 1,     ///< SLIC once on the (resized) union of the candidates, then intersect.
};

/// All tunable values. One instance serves every sequence: no per-sequence tuning.
/// Its data members are exactly the entries of params.def, in that order, with their defaults;
/// see there (and docs/ACCURACY.md, "The parameters' history") for what each one does.
struct Params {
#define SHT_PARAM(type, name, default_value, min, max, stage, reinit, description) \
  type name = default_value;
#include "sht_tracker/params.def"
#undef SHT_PARAM

  /// The σ of log-scale in force: scale_filter_sigma_scale with the scale filter, else
  /// sigma_scale.
  double effectiveSigmaScale() const {
    return use_scale_filter ? scale_filter_sigma_scale : sigma_scale;
  }

  /// Every problem found, one message per bad value naming it and its allowed range.
  std::vector<std::string> validate() const;
  /// True when validate() finds nothing.
  bool valid() const { return validate().empty(); }

  /// Set one parameter from text ("600", "0.5", "true"). Returns false and fills *error on an
  /// unknown name or unparsable value (range is checked by validate()).
  bool set(const std::string& name, const std::string& value, std::string* error);
  /// Current value of a parameter as text; empty if the name is unknown.
  std::string get(const std::string& name) const;
};

/// Kind of a parameter in the table.
enum class ParamType { kBool, kInt, kDouble };

/// One row of the parameter table (drives --set, YAML files, dynamic_reconfigure and docs),
/// generated from params.def.
struct ParamInfo {
  std::string name;
  ParamType type;
  double min_value;
  double max_value;
  /// general, particle_filter, l2rls, global_search, superpixel, refinement,
  /// translation_filter, shape_filters, status
  std::string stage;
  bool needs_reinit;        ///< true: a change applies at the next init only
  std::string description;
  std::function<double(const Params&)> read;
  std::function<void(Params&, double)> write;
};

/// The table of all parameters, in params.def's order.
const std::vector<ParamInfo>& paramTable();

}  // namespace sht
