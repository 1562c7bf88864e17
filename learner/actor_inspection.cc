#include "learner/actor_inspection.h"

#include <sys/stat.h>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "common/files.h"
#include "common/random.h"
#include "learner/checkpoint.h"
#include "learner/ddpg_agent.h"
#include "run/run_config.h"
#include "sim/env_factory.h"

namespace hbf {
namespace {

bool IsFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

// What a learner is: its environment and its members.
struct LearnerSet {
  std::string env;
  EnvOptions env_options;
  std::vector<InspectedActor> actors;  // ddpg and checkpoint filled in
};

// The config.ini of hbf-train-single: [run] env, grl_compat, ...; [ddpg]
// every DDPG key.
LearnerSet ReadSingleConfig(const std::string& dir, const std::string& text) {
  const std::string path = dir + "/config.ini";
  std::istringstream in(text);
  LearnerSet set;
  InspectedActor actor;
  actor.checkpoint = dir + "/checkpoint.bin";
  std::string section, line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    line = Trim(line);
    if (line.empty() || line[0] == '#' || line[0] == ';') continue;
    const std::string where = path + ":" + std::to_string(line_number) + ": ";
    if (line.front() == '[' && line.back() == ']') {
      section = line.substr(1, line.size() - 2);
      continue;
    }
    const size_t eq = line.find('=');
    if (eq == std::string::npos) {
      throw std::invalid_argument(where + "expected 'key = value': " + line);
    }
    const std::string key = Trim(line.substr(0, eq));
    const std::string value = Trim(line.substr(eq + 1));
    try {
      if (section == "ddpg") {
        SetDdpgConfigValue(&actor.ddpg, key, value);
      } else if (section == "run" && key == "env") {
        set.env = value;
      } else if (section == "run" && key == "grl_compat") {
        set.env_options.grl_compat = value == "1" || value == "true";
      }
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + e.what());
    }
  }
  if (set.env.empty()) {
    throw std::invalid_argument(path + ": no [run] env");
  }
  set.actors.push_back(actor);
  return set;
}

// The effective config of an ensemble run as hbf-sim wrote it.
LearnerSet ReadEnsembleConfig(const std::string& dir, const std::string& text) {
  const std::string path = dir + "/config.ini";
  RunConfig config;
  try {
    config = ParseEffectiveConfig(text);
  } catch (const std::exception& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
  LearnerSet set;
  set.env = config.env;
  set.env_options = config.env_options;
  for (int m = 0; m < config.num_members(); ++m) {
    InspectedActor actor;
    actor.member = m;
    actor.ddpg = config.members[m].ddpg;
    char name[40];
    std::snprintf(name, sizeof(name), "/checkpoints/member_%02d.ckpt", m);
    actor.checkpoint = dir + name;
    set.actors.push_back(actor);
  }
  return set;
}

// The encoded observations along one episode, as columns.
template <typename Policy>
void AppendEpisode(Environment* env, bool test, const Policy& policy,
                   std::vector<Eigen::VectorXf>* states) {
  env->Reset(test);
  for (int t = 0; t < env->Spec().max_episode_steps; ++t) {
    const Eigen::VectorXd obs = env->EncodedObservation();
    states->push_back(obs.cast<float>());
    const StepResult r = env->Step(policy(obs, t));
    if (r.absorbing || r.timeout) break;
  }
}

Eigen::MatrixXf Columns(const std::vector<Eigen::VectorXf>& states, int rows) {
  Eigen::MatrixXf m(rows, static_cast<Eigen::Index>(states.size()));
  for (size_t i = 0; i < states.size(); ++i) m.col(i) = states[i];
  return m;
}

}  // namespace

std::vector<InspectedActor> InspectActors(
    const ActorInspectionOptions& options) {
  if (options.episodes < 1) {
    throw std::invalid_argument("episodes must be >= 1");
  }
  const std::string& dir = options.run_dir;
  if (!IsFile(dir + "/config.ini")) {
    throw std::invalid_argument(dir + ": not a run folder (no config.ini)");
  }
  // hbf-train-single's config has [run] checkpoint_in, hbf-sim's never.
  const std::string text = ReadFile(dir + "/config.ini");
  const bool single =
      ("\n" + text).find("\ncheckpoint_in =") != std::string::npos;
  const LearnerSet set =
      single ? ReadSingleConfig(dir, text) : ReadEnsembleConfig(dir, text);
  if (set.env == kExternalEnv) {
    throw std::invalid_argument(
        dir +
        ": a run of a plant process (run.env = external); the probe "
        "episodes need one of hbf's own environments");
  }
  std::unique_ptr<Environment> env = MakeEnvironment(set.env, set.env_options);
  const EnvSpec& spec = env->Spec();

  // The probe episodes every actor is measured on: a swept action that
  // crosses the whole range about every 9 steps.
  std::vector<Eigen::VectorXf> shared;
  env->Seed(Rng::Derived(options.seed, 1).NextU64());
  for (int e = 1; e < options.episodes; ++e) {
    AppendEpisode(
        env.get(), /*test=*/false,
        [&](const Eigen::VectorXd&, int t) {
          const Eigen::VectorXd centre =
              (spec.action_max + spec.action_min) / 2;
          const Eigen::VectorXd half = (spec.action_max - spec.action_min) / 2;
          Eigen::VectorXd a(spec.action_dim);
          for (int d = 0; d < spec.action_dim; ++d) {
            a(d) = centre(d) + half(d) * std::sin(0.7 * t + e + 1.3 * d);
          }
          return a;
        },
        &shared);
  }

  std::vector<InspectedActor> actors = set.actors;
  for (InspectedActor& actor : actors) {
    if (!IsFile(actor.checkpoint)) {
      throw std::invalid_argument(actor.checkpoint + ": no such checkpoint");
    }
    DdpgAgent agent(actor.ddpg, spec.encoded_dim, spec.action_min,
                    spec.action_max, /*member_seed=*/1, /*replay_seed=*/1);
    try {
      LoadCheckpoint(actor.checkpoint, &agent);
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(e.what());
    }
    // Its own test episode, without noise.
    std::vector<Eigen::VectorXf> states;
    env->Seed(Rng::Derived(options.seed, 2).NextU64());
    AppendEpisode(
        env.get(), /*test=*/true,
        [&](const Eigen::VectorXd& obs, int) {
          return agent.Act(obs, /*explore=*/false);
        },
        &states);
    states.insert(states.end(), shared.begin(), shared.end());
    actor.saturation = MeasureActorSaturation(
        agent.ddpg().actor(), Columns(states, spec.encoded_dim));
  }
  return actors;
}

std::string FormatInspection(const std::vector<InspectedActor>& actors) {
  std::string out;
  for (const InspectedActor& a : actors) {
    const ActorSaturation& s = a.saturation;
    char line[512];
    std::snprintf(
        line, sizeof(line),
        "member %d (%s %d-%d, actor_lr %g, critic_lr %g): %lld states, "
        "output pre-activation %.2f .. %.2f, exactly on a bound in %.1f %% of "
        "the outputs%s",
        a.member, GetDdpgConfigValue(a.ddpg, "activation").c_str(),
        a.ddpg.layer1, a.ddpg.layer2, a.ddpg.actor_lr, a.ddpg.critic_lr,
        static_cast<long long>(s.states), s.min_preactivation,
        s.max_preactivation, 100 * s.PinnedShare(),
        s.Frozen() ? ": FROZEN, no gradient reaches the actor" : "");
    out += line;
    if (s.nonfinite > 0) {
      out += ", " + std::to_string(s.nonfinite) + " non-finite outputs";
    }
    out += "\n";
  }
  return out;
}

}  // namespace hbf
