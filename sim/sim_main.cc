// hbf-sim: the environment and experiment loop of one run (docs/running.md).
//   hbf-sim --config configs/pendulum/good.ini [--section.key value ...]
//   hbf-sim --resume RUN  continues a stopped run (docs/resume.md)
//   hbf-sim --check ...   validates, prints the effective config, exits
//   hbf-sim --list-keys   prints every configuration key (TSV), exits
#include <cstdio>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/files.h"
#include "common/process_main.h"
#include "common/run_key_policy.h"
#include "common/signals.h"
#include "run/member_resources.h"
#include "run/run_config.h"
#include "sim/env_factory.h"
#include "sim/sim_process.h"

int main(int argc, char** argv) {
  return hbf::RunMain("hbf-sim", [&]() -> int {
    // --check and --list-keys are ours; everything else is a configuration
    // key or file.
    bool check_only = false;
    std::string resume_folder;
    std::vector<const char*> args;
    for (int i = 0; i < argc; ++i) {
      if (i > 0 && std::strcmp(argv[i], "--check") == 0) {
        check_only = true;
      } else if (i > 0 && std::strcmp(argv[i], "--list-keys") == 0) {
        // name, type, default, accepted values, help; one line per key.
        std::fputs(hbf::FormatKeyList(hbf::RunConfigKeys()).c_str(), stdout);
        return hbf::kExitOk;
      } else if (i > 0 && std::strcmp(argv[i], "--resume") == 0) {
        if (i + 1 >= argc)
          throw hbf::ConfigError("--resume needs a run folder");
        resume_folder = argv[++i];
      } else {
        args.push_back(argv[i]);
      }
    }
    hbf::Settings settings = hbf::MakeRunSettings();
    if (!resume_folder.empty()) {
      // The run's own configuration (docs/resume.md); the folder is where
      // it is now.
      const std::vector<std::string> overrides(args.begin() + 1, args.end());
      settings = hbf::ResumeSettings(resume_folder, overrides);
      settings.Set("run.out", resume_folder);
    } else {
      std::string help;
      if (!settings.ParseCommandLine(static_cast<int>(args.size()), args.data(),
                                     &help)) {
        std::printf(
            "hbf-sim: runs the environment and the experiment of one run.\n"
            "usage: hbf-sim --config FILE.ini [--section.key value ...]\n"
            "       hbf-sim --resume RUN_FOLDER [--lcm.key value ...]  "
            "(continue a stopped run from its newest checkpoint set)\n"
            "       hbf-sim --check ...  (validate and print the effective "
            "configuration)\n"
            "       hbf-sim --list-keys  (every key: name, type, default, "
            "accepted, help; tab-separated)\n\n%s",
            help.c_str());
        return hbf::kExitOk;
      }
    }
    hbf::RunConfig config = hbf::ResolveRunConfig(&settings);
    try {
      // The key file and the ttl=1 policy, before anything starts (here,
      // not in ResolveRunConfig: the learners resolve the announced
      // configuration, whose key file path names a file of this host).
      hbf::ResolveRunKey(config.lcm_url, config.key_file, config.insecure);
    } catch (const std::invalid_argument& e) {
      throw hbf::ConfigError(std::string("lcm.key_file: ") + e.what());
    }
    // The environment must build too (e.g. the half-cheetah model loads),
    // and every member must fit in memory. A plant process (run.env =
    // external) is known only once it has joined: hbf-sim checks it then.
    if (!config.external_plant()) {
      const hbf::EnvSpec spec =
          hbf::MakeEnvironment(config.env, config.env_options)->Spec();
      if (config.realtime && config.control_period_ms <= 0) {
        // The environment's control step; announced, so every process
        // reads the same period and deadline.
        settings.Set("run.control_period_ms",
                     hbf::FormatExact(spec.control_step_s * 1000));
        config = hbf::ResolveRunConfig(&settings);
      }
      const std::string warning =
          hbf::CheckMemberMemory(config, spec.encoded_dim, spec.action_dim,
                                 hbf::PhysicalMemoryBytes());
      if (!warning.empty())
        std::fprintf(stderr, "hbf-sim: warning: %s\n", warning.c_str());
    }
    std::optional<hbf::ResumePoint> resume;
    if (!resume_folder.empty()) {
      resume = hbf::FindResumePoint(resume_folder, config);
    }
    const std::string effective = settings.ToIni();
    if (check_only) {
      std::fputs(effective.c_str(), stdout);
      return hbf::kExitOk;
    }
    std::fprintf(stderr, "[sim] effective configuration:\n%s",
                 effective.c_str());
    hbf::InstallStopHandlers();
    hbf::SimProcess sim(config, settings, std::move(resume));
    return sim.Run();
  });
}
