// hbf-sim: the environment and experiment loop of one run (docs/running.md).
//   hbf-sim --config configs/pendulum/good.ini [--section.key value ...]
#include <cstdio>
#include <string>

#include "common/process_main.h"
#include "common/run_config.h"
#include "common/signals.h"
#include "sim/sim_process.h"

int main(int argc, char** argv) {
  return hbf::RunMain("hbf-sim", [&]() -> int {
    hbf::Settings settings = hbf::MakeRunSettings();
    std::string help;
    if (!settings.ParseCommandLine(argc, argv, &help)) {
      std::printf(
          "hbf-sim: runs the environment and the experiment of one run.\n"
          "usage: hbf-sim --config FILE.ini [--section.key value ...]\n\n%s",
          help.c_str());
      return hbf::kExitOk;
    }
    const hbf::RunConfig config = hbf::ResolveRunConfig(&settings);
    const std::string effective = settings.ToIni();
    std::fprintf(stderr, "[sim] effective configuration:\n%s",
                 effective.c_str());
    hbf::InstallStopHandlers();
    hbf::SimProcess sim(config, effective);
    return sim.Run();
  });
}
