#include "node_params.hpp"

#include <cstdio>
#include <set>
#include <sstream>

#include "sht_tracker/params.hpp"

namespace sht_tracker {

std::vector<std::string> validateNodeParams(NodeParams* p) {
  std::vector<std::string> errors;
  char text[200];
  if (p->debug_target < 1) {
    std::snprintf(text, sizeof(text),
                  "~debug_target = %d is not a target id (ids start at 1); using 1",
                  p->debug_target);
    errors.push_back(text);
    p->debug_target = 1;
  }
  if (p->frame_buffer_size < 1 || p->frame_buffer_size > 1000) {
    std::snprintf(text, sizeof(text), "~frame_buffer_size = %d is outside [1, 1000]; using 10",
                  p->frame_buffer_size);
    errors.push_back(text);
    p->frame_buffer_size = 10;
  }
  if (!(p->frame_buffer_bytes >= 1.0 && p->frame_buffer_bytes <= 1e13)) {
    std::snprintf(text, sizeof(text), "~frame_buffer_bytes = %g is outside [1, 1e13]; using %zu",
                  p->frame_buffer_bytes, FrameBuffer::kDefaultMaxBytes);
    errors.push_back(text);
    p->frame_buffer_bytes = double(FrameBuffer::kDefaultMaxBytes);
  }
  const std::vector<std::string> problems = p->thresholds.validate();
  if (!problems.empty()) {
    errors.push_back("diagnostics parameters rejected, the defaults stay in force: " +
                     joinProblems(problems));
    p->thresholds = DiagnosticThresholds();
  }
  return errors;
}

const std::vector<std::string>& nodeParamNames() {
  static const std::vector<std::string> names = {
      "compressed",           "debug_images",         "debug_target",
      "frame_buffer_size",    "frame_buffer_bytes",   "init_box",
      "opencv_threads",       "image_transport",      "diagnostic_period",
      "diagnostics_timeout",  "diagnostics_max_drop_rate", "diagnostics_min_rate",
      "diagnostics_max_rate", "diagnostics_max_delay"};
  return names;
}

std::vector<std::string> unknownParams(const std::vector<std::string>& names,
                                       const std::string& ns) {
  std::set<std::string> known(nodeParamNames().begin(), nodeParamNames().end());
  for (const sht::ParamInfo& info : sht::paramTable()) known.insert(info.name);
  const std::string prefix = ns + "/";
  std::vector<std::string> unknown;
  for (const std::string& n : names) {
    if (n.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = n.substr(prefix.size());
    if (rest.find('/') != std::string::npos) continue;  // sub-namespaces belong to others
    if (!known.count(rest)) unknown.push_back(n);
  }
  return unknown;
}

std::string joinProblems(const std::vector<std::string>& problems) {
  std::ostringstream os;
  for (size_t i = 0; i < problems.size(); ++i) os << (i ? "; " : "") << problems[i];
  return os.str();
}

std::string joinIds(const std::vector<int>& ids) {
  std::string s;
  for (int id : ids) s += (s.empty() ? "" : ", ") + std::to_string(id);
  return s.empty() ? "none" : s;
}

}  // namespace sht_tracker
