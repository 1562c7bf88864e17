#pragma once

#include <string>
#include <vector>

#include "monitor/monitor_state.h"

namespace hbf {

/// What the screen shows besides the view.
struct ScreenContext {
  std::string url;  // the LCM URL listened to
  int width = 80;   // columns; lines are cut to it
};

/// The lines of one hbf-top frame, plain text (no escape codes), each at
/// most `context.width` characters: the run (environment, strategy, step,
/// steps/s, episode, last test return, ETA), the arbiter, a header and one
/// line per member in the view's order, and the key help.
std::vector<std::string> DrawScreen(const MonitorView& view,
                                    const ScreenContext& context);

/// "4m07s", "1h02m", "12s" for `seconds` >= 0.
std::string FormatDuration(double seconds);

}  // namespace hbf
