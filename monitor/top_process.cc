#include "monitor/top_process.h"

#include <functional>

#include "common/channels.h"
#include "common/clock.h"
#include "common/lcm_bus.h"
#include "common/signals.h"
#include "monitor/monitor_state.h"
#include "monitor/screen.h"
#include "monitor/terminal.h"

namespace hbf {
namespace {

// Subscribes `handler` of `state` to `channel` for messages of type Msg,
// every run (the state chooses the run it follows).
template <class Msg>
void Feed(LcmBus* bus, const std::string& channel, MonitorState* state,
          void (MonitorState::*handler)(const Msg&, int64_t)) {
  bus->Subscribe<Msg>(
      channel,
      [state, handler](const Msg& msg, const std::string&) {
        (state->*handler)(msg, MonotonicMicros());
      },
      /*filter_run=*/false);
}

}  // namespace

int RunTop(const TopOptions& options) {
  InstallStopHandlers();
  const std::unique_ptr<LcmBus> owned_bus = OpenBus(options.bus, "[hbf-top]");
  LcmBus& bus = *owned_bus;
  MonitorState state(options.run_id);
  Feed(&bus, kRunChannel, &state, &MonitorState::OnAnnounce);
  Feed(&bus, kActionChannel, &state, &MonitorState::OnAction);
  Feed(&bus, kProposalChannelPattern, &state, &MonitorState::OnProposal);
  Feed(&bus, kReadyChannel, &state, &MonitorState::OnReady);
  Feed(&bus, kLearnerStatusChannelPattern, &state,
       &MonitorState::OnLearnerStatus);
  Feed(&bus, kArbiterStatusChannel, &state, &MonitorState::OnArbiterStatus);
  Feed(&bus, kEpisodeChannel, &state, &MonitorState::OnEpisode);
  Feed(&bus, kRunEndChannel, &state, &MonitorState::OnRunEnd);

  Terminal terminal;
  const int64_t interval_us = static_cast<int64_t>(options.interval_s * 1e6);
  int64_t next_frame = MonotonicMicros();
  while (!StopRequested()) {
    const char key = terminal.ReadKey();
    if (key == 'q' || key == 'Q') break;
    const int64_t now = MonotonicMicros();
    if (now >= next_frame) {
      ScreenContext context;
      context.url = options.bus.lcm_url;
      context.width = terminal.columns();
      terminal.Draw(DrawScreen(state.View(now), context));
      next_frame = now + interval_us;
    }
    // Messages as they come, but at least every 20 ms a look at the keys.
    if (bus.HandleTimeout(20) > 0) bus.HandlePending();
  }
  return 0;
}

}  // namespace hbf
