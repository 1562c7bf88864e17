#include "run/run_config.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "common/channels.h"
#include "common/clock.h"
#include "common/files.h"
#include "common/lcm_url.h"
#include "common/random.h"

namespace hbf {

namespace {

std::string MemberKey(int member, const std::string& key) {
  return "member." + std::to_string(member) + "." + key;
}

// New run ids: positive, from the clock and the process id.
int64_t NewRunId() {
  Rng rng(static_cast<uint64_t>(WallMicros()) ^
          (static_cast<uint64_t>(::getpid()) << 40));
  return static_cast<int64_t>(rng.NextU64() >> 2) + 1;
}

// The real-time keys. The control period may be unknown here (empty: the
// environment's, which hbf-sim fills in); the deadline's default and checks
// follow the period once it is known.
void ResolveRealtimeKeys(Settings* settings, RunConfig* c) {
  Settings& s = *settings;
  c->realtime = s.GetChoice("run.mode") == "realtime";
  c->time_scale = s.GetDouble("run.time_scale");
  c->realtime_priority = s.GetBool("run.realtime_priority");
  c->pin_members = s.GetBool("run.pin_members");
  c->huge_pages = s.GetBool("run.huge_pages");
  c->monitor_wakeup = s.GetBool("run.monitor_wakeup");
  c->max_skipped_ticks = s.GetInt("run.max_skipped_ticks");
  c->control_period_ms =
      s.Has("run.control_period_ms") ? s.GetDouble("run.control_period_ms") : 0;
  if (c->control_period_ms <= 0) {
    c->action_deadline_ms = s.Has("run.action_deadline_ms")
                                ? s.GetDouble("run.action_deadline_ms")
                                : 0;
    return;
  }
  if (!s.Has("run.action_deadline_ms")) {
    s.Set("run.action_deadline_ms", FormatExact(c->control_period_ms / 3));
  }
  c->action_deadline_ms = s.GetDouble("run.action_deadline_ms");
  if (c->action_deadline_ms / c->time_scale < 0.1) {
    throw ConfigError(
        "run.action_deadline_ms = " + FormatShort(c->action_deadline_ms) +
        " at run.time_scale = " + FormatShort(c->time_scale) +
        " leaves less than 0.1 ms of wall clock for a decision");
  }
  if (c->action_deadline_ms >= c->control_period_ms) {
    throw ConfigError(
        "run.action_deadline_ms = " + FormatShort(c->action_deadline_ms) +
        " must be below the control period (" +
        FormatShort(c->control_period_ms) + " ms)");
  }
}

}  // namespace

const std::vector<std::string>& RunEnvironmentNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all = EnvironmentNames();
    all.push_back(kExternalEnv);
    return all;
  }();
  return names;
}

std::vector<ConfigKey> RunConfigKeys() {
  const int64_t k2To40 = int64_t{1} << 40;
  std::vector<ConfigKey> keys = {
      ChoiceKey("run.env", "pendulum", RunEnvironmentNames(),
                "environment: pendulum, cart_pole, cart_double_pole, "
                "half_cheetah, or external (a plant process, "
                "docs/plants.md)"),
      IntKey("run.steps", "10000", 1, k2To40, "learning steps of the run"),
      IntKey("run.test_interval", "10", 0, 100000,
             "learning episodes between test episodes"),
      IntKey("run.max_episodes", "0", 0, k2To40,
             "stop after this many episodes (0 = none)"),
      UintKey("run.seed", "1",
              "run seed: environment, member weights and noise"),
      UintKey("run.replay_seed", "",
              "minibatch seed shared by all members "
              "(empty = derived from run.seed)"),
      IntKey("run.members", "16", 1, kMaxMembers, "ensemble size N, 1..64"),
      IntKey("run.run_id", "", 1, INT64_MAX,
             "run id on every message (empty = new one)"),
      StringKey("run.out", "", "run folder (empty = runs/<run_id>)"),
      BoolKey("run.grl_compat", "false",
              "reproduce the original code's cart-pole and double-pole "
              "quirks"),
      StringKey("run.half_cheetah_model", "",
                "MJCF file (empty = the shipped model)"),
      DoubleKey("run.start_timeout_s", "60", DoubleRange::Closed(0, 86400),
                "seconds to wait for all members before starting with those "
                "present"),
      DoubleKey("run.peer_timeout_s", "5", DoubleRange::Closed(0.5, 3600),
                "seconds of silence after which the sim or the arbiter is "
                "lost"),
      DoubleKey("run.resend_ms", "1000", DoubleRange::Closed(10, 3.6e6),
                "repeat a step whose action has not come after this many ms "
                "(a lost message must not stall the run)"),
      BoolKey("run.progress", "true", "print a progress line"),
      ChoiceKey("run.mode", "lockstep", {"lockstep", "realtime"},
                "lockstep: the plant waits for every decision "
                "(bit-reproducible); realtime: it ticks on the wall clock "
                "(docs/real-time.md)"),
      DoubleKey("run.control_period_ms", "", DoubleRange::Closed(1, 1e5),
                "realtime: the control period in plant time, ms (empty = "
                "the environment's control step)"),
      DoubleKey("run.time_scale", "1", DoubleRange::Closed(0.01, 100),
                "realtime: the plant runs this many times faster than real "
                "time (periods and deadlines are divided by it)"),
      DoubleKey("run.action_deadline_ms", "", DoubleRange::Positive(),
                "realtime: the final action must arrive this long after the "
                "tick, plant-time ms, below the period (empty = a third of "
                "the period)"),
      BoolKey("run.realtime_priority", "true",
              "realtime: run the control threads at SCHED_FIFO and training "
              "at SCHED_IDLE where permitted"),
      BoolKey("run.pin_members", "true",
              "realtime: each learner's acting thread keeps to one CPU, "
              "member m to the (m mod n)-th of the n it may use"),
      BoolKey("run.huge_pages", "true",
              "realtime: the learners keep their networks and replay memory "
              "in transparent huge pages where the kernel offers them"),
      BoolKey("run.monitor_wakeup", "true",
              "realtime: where the machine runs a DAMON memory monitor, "
              "hbf-sim wakes the run's processes after each of its samples, "
              "between two ticks"),
      IntKey("run.max_skipped_ticks", "0", -1, k2To40,
             "realtime: a run that skipped more ticks (the sim or the plant "
             "came to them more than a period late) completes, but exits 4; "
             "-1 = any number (the status names them either way)"),
      IntKey("run.checkpoint_every_episodes", "10", 0, 1000000,
             "built-in environments: every this many learning episodes the "
             "whole run "
             "writes a checkpoint set into <run.out>/resume/, from which "
             "run_local.sh --resume continues it (docs/resume.md); 0 = "
             "none"),
      BoolKey("run.record_actions", "false",
              "write every executed action to actions.csv in the run "
              "folder"),
      StringKey("plant.name", "",
                "run.env = external: the plant to join (plant_spec_t.name; "
                "empty = the first that announces itself)"),
      DoubleKey("plant.timeout_s", "3", DoubleRange::Closed(0.1, 3600),
                "run.env = external: the plant is lost when nothing is heard "
                "from it, or no usable answer comes, for this long"),
      StringKey("lcm.url", kDefaultLcmUrl, "LCM URL (each run its own port)"),
      StringKey("lcm.key_file", "",
                "run key file (hbf-keygen FILE): authenticates every "
                "message; required for ttl=1 unless lcm.insecure"),
      BoolKey("lcm.insecure", "false",
              "run ttl=1 without authentication (isolated networks only; "
              "every process warns)"),
      IntKey("lcm.recv_buf_size", std::to_string(kDefaultReceiveBufferBytes), 0,
             1 << 30, "kernel receive buffer asked for udpm sockets, bytes"),
      ChoiceKey("arbiter.strategy", "DC-ED-DC", StrategyPresetNames(),
                "strategy name (docs/strategies.md)"),
      DoubleKey("arbiter.deadline_ms", "30000", DoubleRange::Closed(1, 3.6e6),
                "longest wait for the proposals of one step, ms"),
      DoubleKey("arbiter.heartbeat_timeout_ms", "1000",
                DoubleRange::Closed(50, 3.6e6),
                "a member whose heartbeat is older is not waited for, ms"),
      IntKey("arbiter.silent_steps", "3", 1, 1000000,
             "a member missing this many steps in a row is not waited for"),
      DoubleKey("arbiter.decide_margin_ms", "1", DoubleRange::Closed(0, 1e4),
                "realtime: the arbiter decides this many wall ms before the "
                "sim's action deadline"),
      DoubleKey("learner.heartbeat_hz", "10", DoubleRange::Closed(1, 1000),
                "learner status messages per second"),
      DoubleKey("learner.rejoin_timeout_s", "60", DoubleRange::Closed(0, 86400),
                "seconds a learner that lost the sim waits for it to come "
                "back before it gives up (0 = give up at once)"),
      BoolKey("learner.save_replay", "false",
              "checkpoints include the replay memory"),
      StringKey("learner.checkpoint_dir", "",
                "checkpoint folder (empty = <run.out>/checkpoints)"),
  };
  for (ConfigKey key : StrategyConfigTable().Keys("arbiter.")) {
    key.help += "; empty = the preset's";
    keys.push_back(key);
  }
  for (ConfigKey key : DdpgConfigTable().Keys("ddpg.")) {
    key.help += " (every member; docs/learner.md)";
    keys.push_back(key);
  }
  for (ConfigKey key : DdpgConfigTable().Keys("member.N.")) {
    key.default_value = "";
    key.help = "member N's " + key.name.substr(9) + " (empty = ddpg." +
               key.name.substr(9) + ")";
    keys.push_back(key);
  }
  keys.push_back(StringKey("member.N.checkpoint", "",
                           "start member N from this checkpoint file "
                           "(empty = from scratch)"));
  keys.push_back(BoolKey("member.N.learning", "",
                         "false: member N acts but never learns (empty = "
                         "true)"));
  return keys;
}

Settings MakeRunSettings() {
  // member.N.* once per member, without help (--help stays short).
  std::vector<ConfigKey> keys;
  std::vector<ConfigKey> member_keys;
  for (const ConfigKey& key : RunConfigKeys()) {
    if (key.name.rfind("member.N.", 0) == 0) {
      member_keys.push_back(key);
    } else {
      keys.push_back(key);
    }
  }
  for (int m = 0; m < kMaxMembers; ++m) {
    for (ConfigKey key : member_keys) {
      key.name = MemberKey(m, key.name.substr(9));
      key.help = "";
      keys.push_back(key);
    }
  }
  return Settings(std::move(keys));
}

RunConfig ResolveRunConfig(Settings* settings) {
  Settings& s = *settings;
  RunConfig c;
  c.env = s.GetChoice("run.env");
  c.steps = s.GetInt("run.steps");
  c.test_interval = static_cast<int>(s.GetInt("run.test_interval"));
  c.max_episodes = s.GetInt("run.max_episodes");
  c.checkpoint_every_episodes =
      static_cast<int>(s.GetInt("run.checkpoint_every_episodes"));
  c.seed = s.GetUint("run.seed");
  if (!s.Has("run.replay_seed")) {
    s.Set("run.replay_seed",
          std::to_string(Rng::Derived(c.seed, 0xA11CE).NextU64() >> 1));
  }
  c.replay_seed = s.GetUint("run.replay_seed");
  const int n = static_cast<int>(s.GetInt("run.members"));
  if (!s.Has("run.run_id")) s.Set("run.run_id", std::to_string(NewRunId()));
  c.run_id = s.GetInt("run.run_id");
  if (!s.Has("run.out")) s.Set("run.out", "runs/" + std::to_string(c.run_id));
  c.out = s.GetString("run.out");
  c.env_options.grl_compat = s.GetBool("run.grl_compat");
  c.env_options.half_cheetah_model = s.GetString("run.half_cheetah_model");
  c.start_timeout_s = s.GetDouble("run.start_timeout_s");
  c.peer_timeout_s = s.GetDouble("run.peer_timeout_s");
  c.resend_ms = s.GetDouble("run.resend_ms");
  c.progress = s.GetBool("run.progress");
  c.record_actions = s.GetBool("run.record_actions");
  ResolveRealtimeKeys(&s, &c);
  c.plant_name = s.GetString("plant.name");
  for (char ch : c.plant_name) {
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' &&
        ch != '-' && ch != '.') {
      throw ConfigError("plant.name = '" + c.plant_name +
                        "': a plant name holds only letters, digits, '_', "
                        "'-' and '.'");
    }
  }
  c.plant_timeout_s = s.GetDouble("plant.timeout_s");

  c.lcm_url = s.GetString("lcm.url");
  try {
    ValidateLcmUrl(c.lcm_url);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("lcm.url: ") + e.what());
  }
  c.recv_buf_size = static_cast<int>(s.GetInt("lcm.recv_buf_size"));
  c.key_file = s.GetString("lcm.key_file");
  c.insecure = s.GetBool("lcm.insecure");

  // Strategy: the preset, then any stage key given explicitly.
  try {
    c.strategy = StrategyPreset(s.GetString("arbiter.strategy"));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("arbiter.strategy: ") + e.what());
  }
  for (const std::string& key : StrategyKeys()) {
    if (!s.Has("arbiter." + key)) continue;
    try {
      SetStrategyKey(key, s.GetString("arbiter." + key), &c.strategy);
    } catch (const std::invalid_argument& e) {
      throw ConfigError("arbiter." + std::string(e.what()));
    }
  }
  try {
    ValidateStrategyConfig(c.strategy);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("arbiter: ") + e.what());
  }
  c.deadline_ms = s.GetDouble("arbiter.deadline_ms");
  c.heartbeat_timeout_ms = s.GetDouble("arbiter.heartbeat_timeout_ms");
  c.silent_steps = static_cast<int>(s.GetInt("arbiter.silent_steps"));
  c.decide_margin_ms = s.GetDouble("arbiter.decide_margin_ms");
  if (c.realtime && c.control_period_ms > 0 &&
      c.decide_margin_ms >= c.action_deadline_ms / c.time_scale) {
    throw ConfigError(
        "arbiter.decide_margin_ms = " + FormatShort(c.decide_margin_ms) +
        " must be below the wall-clock action deadline (" +
        FormatShort(c.action_deadline_ms / c.time_scale) +
        " ms = run.action_deadline_ms / run.time_scale)");
  }

  c.heartbeat_hz = s.GetDouble("learner.heartbeat_hz");
  c.rejoin_timeout_s = s.GetDouble("learner.rejoin_timeout_s");
  c.save_replay = s.GetBool("learner.save_replay");
  c.checkpoint_dir = s.GetString("learner.checkpoint_dir");
  c.checkpoint_dir_set = !c.checkpoint_dir.empty();
  if (c.checkpoint_dir.empty()) c.checkpoint_dir = c.out + "/checkpoints";

  // Members: [ddpg] for all, [member.N] per member.
  DdpgConfig base;
  for (const std::string& key : DdpgConfigKeys()) {
    try {
      SetDdpgConfigValue(&base, key, s.GetString("ddpg." + key));
    } catch (const std::invalid_argument& e) {
      throw ConfigError("ddpg." + std::string(e.what()));
    }
  }
  // Each problem message starts with the key, so the section prefix names
  // the configuration key exactly.
  const std::vector<std::string> base_problems = Validate(base);
  if (!base_problems.empty()) throw ConfigError("ddpg." + base_problems[0]);
  for (int m = 0; m < kMaxMembers; ++m) {
    MemberConfig member;
    member.ddpg = base;
    for (const std::string& key : DdpgConfigKeys()) {
      const std::string name = MemberKey(m, key);
      if (!s.Has(name)) continue;
      if (m >= n) {
        throw ConfigError(name +
                          " is set, but run.members = " + std::to_string(n) +
                          " (members are 0.." + std::to_string(n - 1) + ")");
      }
      try {
        SetDdpgConfigValue(&member.ddpg, key, s.GetString(name));
      } catch (const std::invalid_argument& e) {
        throw ConfigError("member." + std::to_string(m) + "." + e.what());
      }
    }
    if (s.Has(MemberKey(m, "checkpoint")) || s.Has(MemberKey(m, "learning"))) {
      if (m >= n) {
        throw ConfigError(MemberKey(m, "checkpoint/learning") +
                          " is set, but run.members = " + std::to_string(n));
      }
    }
    member.checkpoint = s.GetString(MemberKey(m, "checkpoint"));
    member.learning =
        !s.Has(MemberKey(m, "learning")) || s.GetBool(MemberKey(m, "learning"));
    if (m >= n) continue;
    const std::vector<std::string> problems = Validate(member.ddpg);
    if (!problems.empty()) {
      throw ConfigError("member." + std::to_string(m) + "." + problems[0]);
    }
    c.members.push_back(member);
  }
  return c;
}

RunConfig ParseEffectiveConfig(const std::string& ini_text) {
  Settings settings = MakeRunSettings();
  settings.ParseIniText(ini_text, "announced config");
  return ResolveRunConfig(&settings);
}

uint64_t MemberSeed(const RunConfig& config, int member) {
  return Rng::Derived(config.seed, static_cast<uint64_t>(member) + 1).NextU64();
}

int64_t WallPeriodUs(const RunConfig& config) {
  return static_cast<int64_t>(config.control_period_ms * 1000 /
                              config.time_scale);
}

int64_t WallActionDeadlineUs(const RunConfig& config) {
  return static_cast<int64_t>(config.action_deadline_ms * 1000 /
                              config.time_scale);
}

int64_t ArbiterRealtimeDeadlineUs(const RunConfig& config) {
  return std::max<int64_t>(
      0, WallActionDeadlineUs(config) -
             static_cast<int64_t>(config.decide_margin_ms * 1000));
}

std::string MemberCheckpointPath(const RunConfig& config, int member) {
  char name[32];
  std::snprintf(name, sizeof(name), "/member_%02d.ckpt", member);
  return config.checkpoint_dir + name;
}

}  // namespace hbf
