#include "run/skipped_ticks.h"

#include <cstdio>

namespace hbf {

std::string SkippedTicks::Describe() const {
  if (skipped <= 0) return "";
  std::string text =
      std::to_string(skipped) +
      (skipped == 1 ? " tick was skipped" : " ticks were skipped");
  if (plant_process) {
    text += " (the plant process's states skipped them)";
  } else if (stalled_us > 0) {
    char seconds[32];
    std::snprintf(seconds, sizeof(seconds), "%.1f", stalled_us * 1e-6);
    text += std::string(" (the sim did not run for ") + seconds + " s)";
  } else {
    text += " (the sim came to them more than a period late)";
  }
  return text;
}

}  // namespace hbf
