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

#include "common/clock.h"
#include "common/lcm_bus.h"
#include "common/process_main.h"
#include "common/run_key_policy.h"
#include "common/settings.h"
#include "common/signals.h"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  return hbf::RunMain("hbf-logger", [&]() -> int {
    std::string url, output, channels, key_file;
    bool insecure = false;
    po::options_description description(
        "hbf-logger: records every LCM channel into an LCM log file.\noptions");
    description.add_options()("help,h", "print this help")(
        "lcm-url",
        po::value<std::string>(&url)->default_value(hbf::kDefaultLcmUrl),
        "LCM URL to record")(
        "key-file", po::value<std::string>(&key_file),
        "run key file: record only authenticated messages (required for "
        "ttl=1 unless --insecure)")(
        "insecure", po::bool_switch(&insecure),
        "run a ttl=1 URL without a key (isolated networks only; warns)")(
        "output", po::value<std::string>(&output)->required(),
        "log file to write (overwritten)")(
        "channels", po::value<std::string>(&channels)->default_value(".*"),
        "channels to record (LCM regular expression)");
    po::variables_map vm;
    try {
      po::store(po::parse_command_line(argc, argv, description), vm);
      if (vm.count("help") != 0) {
        std::cout << description;
        return hbf::kExitOk;
      }
      po::notify(vm);
    } catch (const po::error& e) {
      throw hbf::ConfigError(std::string("command line: ") + e.what());
    }
    hbf::ValidateLcmUrl(url);
    hbf::ResolveRunKey(url, key_file, insecure);  // before the log exists
    lcm::LogFile log(output, "w");
    if (!log.good()) {
      throw std::invalid_argument("cannot write log file '" + output + "'");
    }
    hbf::InstallStopHandlers();
    hbf::LcmBus bus(url);
    hbf::ConfigureRunKey(&bus, key_file, insecure, "[hbf-logger]");
    int64_t events = 0;
    int64_t bytes = 0;
    bus.SubscribeRaw(channels, [&](const lcm::ReceiveBuffer& buffer,
                                   const std::string& channel) {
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
    std::fprintf(stderr, "[logger] recording %s into %s\n", url.c_str(),
                 output.c_str());
    int64_t last_flush = hbf::MonotonicMicros();
    while (!hbf::StopRequested()) {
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
