// hbf-logger: records every LCM channel of a run into an LCM log file, in
// the standard format that lcm-logplayer, lcm-spy and hbf-arbiter-offline
// read.
//
// Why not Debian's lcm-logger 1.3.1: it subscribes with LCM's default queue
// of about 30 messages, which drops the newest messages silently whenever
// the logger is descheduled for a few milliseconds; with 16 learners on 2
// cores it lost 177 of 2400 final actions of a short pendulum run here. This
// logger drains with an unbounded queue (docs/running.md, "Logging").
//
//   hbf-logger --lcm-url URL --output FILE.lcmlog [--channels REGEX]
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <string>

#include <boost/program_options.hpp>
#include <lcm/lcm-cpp.hpp>

#include "common/boundary_stop.h"
#include "common/bus_params.h"
#include "common/channels.h"
#include "common/clock.h"
#include "common/command_line.h"
#include "common/lcm_bus.h"
#include "common/process_main.h"
#include "common/settings.h"
#include "common/signals.h"
#include "common/wire_check.h"
#include "hbf/run_announce_t.hpp"
#include "hbf/wire_rules.hpp"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  return hbf::RunMain("hbf-logger", [&]() -> int {
    std::string output, channels;
    hbf::BusParams bus_params;
    po::options_description description(
        "hbf-logger: records every LCM channel into an LCM log file.\noptions");
    description.add_options()("help,h", "print this help");
    // With a key file it records only authenticated messages.
    hbf::AddBusOptions(&description, &bus_params, "LCM URL to record", false);
    description.add_options()("output",
                              po::value<std::string>(&output)->required(),
                              "log file to write (overwritten)")(
        "channels", po::value<std::string>(&channels)->default_value(".*"),
        "channels to record (LCM regular expression)");
    if (!hbf::ParseCommandLine(argc, argv, description)) return hbf::kExitOk;
    hbf::CheckBusParams(bus_params);  // before the log exists
    lcm::LogFile log(output, "w");
    if (!log.good()) {
      throw std::invalid_argument("cannot write log file '" + output + "'");
    }
    hbf::InstallStopHandlers();
    const std::unique_ptr<hbf::LcmBus> owned_bus =
        hbf::OpenBus(bus_params, "[hbf-logger]");
    hbf::LcmBus& bus = *owned_bus;
    int64_t events = 0;
    int64_t bytes = 0;
    // A Ctrl-C reaches the logger with the rest of the group: while the sim
    // announces that it stops at the episode's end (phase STOPPING), the
    // logger records on until the run's end (docs/resume.md).
    bool sim_stopping = false;
    bool run_ended = false;
    bus.SubscribeRaw(channels, [&](const lcm::ReceiveBuffer& buffer,
                                   const std::string& channel) {
      if (channel == hbf::kRunChannel) {
        // Checked: a forged length must not reach lcm-gen's decoder.
        hbf::run_announce_t msg;
        try {
          if (hbf::CheckedDecode(buffer.data, buffer.data_size, &msg).ok() &&
              msg.phase == hbf::run_announce_t::STOPPING) {
            sim_stopping = true;
          }
        } catch (const std::exception&) {
          // Undecodable: recorded as it came, followed by nothing.
        }
      } else if (channel == hbf::kRunEndChannel) {
        run_ended = true;
      }
      lcm::LogEvent event;
      event.eventnum = events;
      event.timestamp = hbf::WallMicros();
      event.channel = channel;
      event.datalen = static_cast<int32_t>(buffer.data_size);
      event.data = buffer.data;
      if (log.writeEvent(&event) != 0) {
        throw std::runtime_error("cannot write to '" + output + "'");
      }
      events++;
      bytes += buffer.data_size;
    });
    std::fprintf(stderr, "[logger] recording %s into %s\n",
                 bus_params.lcm_url.c_str(), output.c_str());
    int64_t last_flush = hbf::MonotonicMicros();
    const hbf::FollowSimStopRule stop_rule;
    int64_t polled_us = 0;
    int64_t ended_us = -1;
    while (true) {
      const hbf::StopSignals signals = hbf::ReadStopSignals();
      if (stop_rule.StopNow(signals, sim_stopping, polled_us)) break;
      if (signals.requested && run_ended) {
        // The run's last messages (repeated run ends, final statuses).
        if (ended_us < 0) ended_us = hbf::MonotonicMicros();
        if (hbf::MonotonicMicros() - ended_us > 500'000) break;
      }
      polled_us = hbf::MonotonicMicros();
      bus.HandleTimeout(100);
      if (hbf::MonotonicMicros() - last_flush > 200'000) {
        std::fflush(log.getFilePtr());
        last_flush = hbf::MonotonicMicros();
      }
    }
    bus.HandlePending();
    std::fflush(log.getFilePtr());
    std::fprintf(
        stderr, "[logger] %lld events, %lld bytes%s\n",
        static_cast<long long>(events), static_cast<long long>(bytes),
        bus.authenticated()
            ? ("; " + std::to_string(bus.counters().unauthenticated.load()) +
               " unauthenticated messages not recorded")
                  .c_str()
            : "");
    return hbf::kExitOk;
  });
}
