#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "arbiter/strategy_config.h"
#include "common/settings.h"
#include "learner/ddpg_config.h"
#include "sim/env_factory.h"

namespace hbf {

/// run.env of a run whose environment is a plant process (docs/plants.md).
inline constexpr const char* kExternalEnv = "external";

/// The values run.env accepts: the built-in environments and external.
const std::vector<std::string>& RunEnvironmentNames();

/// One ensemble member: its DDPG hyperparameters and how it starts.
struct MemberConfig {
  DdpgConfig ddpg;
  std::string checkpoint;  // start from this checkpoint ("" = from scratch)
  bool learning = true;    // false: a pre-learned member that only acts
};

/// Everything a run is: the one configuration that hbf-sim announces and
/// every process reads (docs/config.md lists every key).
struct RunConfig {
  // [run]
  std::string env = "pendulum";
  EnvOptions env_options;
  int64_t steps = 10000;     // learning steps (the run ends at the first
                             // learning-episode start at or past this)
  int test_interval = 10;    // learning episodes between test episodes
  int64_t max_episodes = 0;  // 0 = no limit
  uint64_t seed = 1;
  uint64_t replay_seed = 0;  // run-wide minibatch seed
  int64_t run_id = 0;
  std::string out;  // run folder
  double start_timeout_s = 60;
  double peer_timeout_s = 5;  // silence after which the sim/arbiter is lost
  double resend_ms = 1000;    // repeat an unanswered step this often
  bool checkpoint_dir_set = false;  // learner.checkpoint_dir given explicitly
  bool progress = true;
  bool record_actions = false;  // actions.csv: every executed action
  // Real time (docs/real-time.md): the plant ticks on the wall clock.
  bool realtime = false;          // run.mode = realtime
  double control_period_ms = 0;   // plant time; 0 = not known yet (the
                                  // environment's, filled in by hbf-sim)
  double time_scale = 1;          // wall period = period / time_scale
  double action_deadline_ms = 0;  // plant time after the tick
  bool realtime_priority = true;  // SCHED_FIFO / SCHED_IDLE where permitted
  bool pin_members = true;        // each acting thread on one CPU
  bool huge_pages = true;         // learners' training memory in THP
  bool monitor_wakeup = true;     // wake all after a memory-monitor sample
  int64_t max_skipped_ticks = 0;  // more make the run exit 4; -1 = no limit
  int checkpoint_every_episodes = 10;  // whole-run sets (lockstep); 0 = none
  // [plant] (run.env = external)
  std::string plant_name;      // "" = the first plant that joins
  double plant_timeout_s = 3;  // silence or no answer: the plant is lost
  // [lcm]
  std::string lcm_url;
  std::string key_file;   // lcm.key_file: the run key ("" = none)
  bool insecure = false;  // lcm.insecure: ttl=1 without a key
  int recv_buf_size = 0;
  // [arbiter]
  StrategyConfig strategy;
  double deadline_ms = 30000;  // longest wait for the proposals of a step
  double heartbeat_timeout_ms = 1000;  // heartbeat silence = not waited for
  int silent_steps = 3;                // missed steps in a row = not waited for
  double decide_margin_ms = 1;         // realtime: decide this long before the
                                       // sim's action deadline (wall ms)
  // [learner]
  double heartbeat_hz = 10;
  double rejoin_timeout_s = 60;  // a lost sim is waited for this long more
  bool save_replay = false;      // include the replay memory in checkpoints
  std::string checkpoint_dir;    // "" = <out>/checkpoints
  // [ddpg] defaults, [member.N] overrides
  std::vector<MemberConfig> members;

  int num_members() const { return static_cast<int>(members.size()); }
  bool external_plant() const { return env == kExternalEnv; }
};

/// The declaration of every configuration key (name, type, default, range,
/// help), in documentation order; the member keys once, as
/// `member.N.<key>` (what `hbf-sim --list-keys` prints).
std::vector<ConfigKey> RunConfigKeys();

/// Every configuration key with its default (docs/config.md): those of
/// RunConfigKeys(), with `member.N.<key>` for N = 0 .. kMaxMembers-1.
Settings MakeRunSettings();

/// Validates `settings` and builds the run configuration. Throws ConfigError
/// naming the key and the accepted values. Keys left empty that have a
/// derived value (run.run_id, run.replay_seed, run.out) are filled in, and
/// written back to `settings` so that its ToIni() is the effective config.
RunConfig ResolveRunConfig(Settings* settings);

/// Real-time mode: the wall-clock control period and action deadline after
/// the tick, microseconds (plant time divided by run.time_scale).
int64_t WallPeriodUs(const RunConfig& config);
int64_t WallActionDeadlineUs(const RunConfig& config);
/// Real-time mode: how long after receiving a step the arbiter decides at
/// the latest, microseconds.
int64_t ArbiterRealtimeDeadlineUs(const RunConfig& config);

/// Parses an effective config published by hbf-sim.
RunConfig ParseEffectiveConfig(const std::string& ini_text);

/// The seed of member `member`'s weights and noise, derived from the run
/// seed.
uint64_t MemberSeed(const RunConfig& config, int member);

/// The checkpoint file of `member` in the run's checkpoint folder.
std::string MemberCheckpointPath(const RunConfig& config, int member);

}  // namespace hbf
