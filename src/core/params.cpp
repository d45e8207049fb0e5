#include "sht_tracker/params.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace sht {
namespace {

// Each table row reads and writes one field through a member pointer.
template <typename T>
ParamInfo row(const char* name, T Params::*field, double lo, double hi, const char* stage,
              bool reinit, const char* description) {
  ParamInfo info;
  info.name = name;
  if (std::is_same<T, bool>::value) {
    info.type = ParamType::kBool;
  } else if (std::is_same<T, int>::value) {
    info.type = ParamType::kInt;
  } else {
    info.type = ParamType::kDouble;
  }
  info.min_value = lo;
  info.max_value = hi;
  info.stage = stage;
  info.needs_reinit = reinit;
  info.description = description;
  info.read = [field](const Params& p) { return static_cast<double>(p.*field); };
  info.write = [field](Params& p, double v) {
    if (std::is_same<T, bool>::value) {
      p.*field = static_cast<T>(v != 0.0);
    } else if (std::is_same<T, int>::value) {
      // Keep NaN / out-of-int values detectable by validate(): clamp to the int range ends.
      if (!std::isfinite(v)) {
        p.*field = static_cast<T>(-2147483647);
      } else {
        p.*field = static_cast<T>(std::max(-2147483647.0, std::min(2147483647.0, std::round(v))));
      }
    } else {
      p.*field = static_cast<T>(v);
    }
  };
  return info;
}

// The flags params.def writes for needs_reinit.
constexpr bool live = false;
constexpr bool reinit = true;

std::vector<ParamInfo> buildTable() {
  return {
#define SHT_PARAM(type, name, default_value, min, max, stage, needs_reinit, description) \
  row(#name, &Params::name, min, max, #stage, needs_reinit, description),
#include "sht_tracker/params.def"
#undef SHT_PARAM
  };
}

std::string formatValue(double v, ParamType type) {
  std::ostringstream os;
  if (type == ParamType::kBool) {
    os << (v != 0.0 ? "true" : "false");
  } else if (type == ParamType::kInt) {
    os << static_cast<long long>(v);
  } else {
    os.precision(10);
    os << v;
  }
  return os.str();
}

}  // namespace

const std::vector<ParamInfo>& paramTable() {
  static const std::vector<ParamInfo> table = buildTable();
  return table;
}

std::vector<std::string> Params::validate() const {
  std::vector<std::string> errors;
  for (const ParamInfo& info : paramTable()) {
    const double v = info.read(*this);
    if (!std::isfinite(v) || v < info.min_value || v > info.max_value) {
      std::ostringstream os;
      os << info.name << " = " << formatValue(v, info.type) << " is outside the allowed range ["
         << formatValue(info.min_value, info.type) << ", " << formatValue(info.max_value, info.type)
         << "]";
      errors.push_back(os.str());
    }
  }
  if (template_size % 2 != 0) {
    errors.push_back("template_size = " + std::to_string(template_size) +
                     " must be even (the square templates are 2x2 blocks)");
  }
  if (scale_filter_cell != 2 && scale_filter_cell != 4 && scale_filter_cell != 8 &&
      scale_filter_cell != 16) {
    errors.push_back("scale_filter_cell = " + std::to_string(scale_filter_cell) +
                     " must be 2, 4, 8 or 16 (it must divide the 32x32 HOG window)");
  }
  if (scale_filter_scales % 2 == 0) {
    errors.push_back("scale_filter_scales = " + std::to_string(scale_filter_scales) +
                     " must be odd (one sample at the current scale)");
  }
  if (!(tau_low < tau_weight && tau_weight < tau_high)) {
    std::ostringstream os;
    os << "tau_low < tau_weight < tau_high is required, got " << tau_low << ", " << tau_weight
       << ", " << tau_high;
    errors.push_back(os.str());
  }
  if (!(lost_threshold <= low_confidence_threshold)) {
    std::ostringstream os;
    os << "lost_threshold = " << lost_threshold << " must not exceed low_confidence_threshold = "
       << low_confidence_threshold;
    errors.push_back(os.str());
  }
  if (!(occlusion_ratio_add <= occlusion_ratio_skip)) {
    std::ostringstream os;
    os << "occlusion_ratio_add = " << occlusion_ratio_add
       << " must not exceed occlusion_ratio_skip = " << occlusion_ratio_skip;
    errors.push_back(os.str());
  }
  return errors;
}

bool Params::set(const std::string& name, const std::string& value, std::string* error) {
  for (const ParamInfo& info : paramTable()) {
    if (info.name != name) continue;
    double v = 0.0;
    if (info.type == ParamType::kBool) {
      if (value == "true" || value == "1" || value == "True") {
        v = 1.0;
      } else if (value == "false" || value == "0" || value == "False") {
        v = 0.0;
      } else {
        if (error) *error = name + ": '" + value + "' is not a boolean (true/false)";
        return false;
      }
    } else {
      char* end = nullptr;
      v = std::strtod(value.c_str(), &end);
      if (value.empty() || end == nullptr || *end != '\0') {
        if (error) *error = name + ": '" + value + "' is not a number";
        return false;
      }
      if (info.type == ParamType::kInt && std::isfinite(v) && v != std::round(v)) {
        if (error) *error = name + ": '" + value + "' is not a whole number";
        return false;
      }
      // A whole number beyond the parameter's range (or non-finite) would be clamped by the
      // int conversion and then reported as a value the user never gave: refuse it here.
      if (info.type == ParamType::kInt && !(v >= info.min_value && v <= info.max_value)) {
        if (error) {
          *error = name + ": '" + value + "' is outside the allowed range [" +
                   formatValue(info.min_value, info.type) + ", " +
                   formatValue(info.max_value, info.type) + "]";
        }
        return false;
      }
    }
    info.write(*this, v);
    return true;
  }
  if (error) *error = "unknown parameter '" + name + "'";
  return false;
}

std::string Params::get(const std::string& name) const {
  for (const ParamInfo& info : paramTable()) {
    if (info.name == name) return formatValue(info.read(*this), info.type);
  }
  return std::string();
}

}  // namespace sht
