#include "mapstation/pipeline/format_duration.hpp"

#include <cmath>
#include <cstdio>

namespace mapstation::pipeline {

std::string formatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "-";
  char text[32];
  if (seconds < 59.95) {
    std::snprintf(text, sizeof(text), "%.1f s", seconds);
    return text;
  }
  const long total = std::lround(seconds);
  const long h = total / 3600, m = (total / 60) % 60, s = total % 60;
  if (h > 0) {
    std::snprintf(text, sizeof(text), "%ld:%02ld:%02ld", h, m, s);
  } else {
    std::snprintf(text, sizeof(text), "%ld:%02ld", m, s);
  }
  return text;
}

}  // namespace mapstation::pipeline
