#include "recognition_support.hpp"

#include <algorithm>
#include <cstdio>


namespace sortcell::cli {

std::string timings_json(const std::vector<std::pair<std::string, double>>& stage_ms,
                         double total_ms) {
  std::string out = "{";
  char buf[64];
  for (const auto& [stage, ms] : stage_ms) {
    std::snprintf(buf, sizeof buf, "%.3f", ms);
    out += "\"" + stage + "\": " + buf + ", ";
  }
  std::snprintf(buf, sizeof buf, "%.3f", total_ms);
  return out + "\"total\": " + buf + "}";
}

}  // namespace sortcell::cli
