#include "learner/ddpg_config.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace hbf {
namespace {

std::string Exact(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", x);
  return buffer;
}

double ParseDouble(const std::string& key, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end == nullptr || *end != '\0') {
    throw std::invalid_argument(key + ": '" + text + "' is not a number");
  }
  return value;
}

int ParseInt(const std::string& key, const std::string& text) {
  char* end = nullptr;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || end == nullptr || *end != '\0' ||
      value < std::numeric_limits<int>::min() ||
      value > std::numeric_limits<int>::max()) {
    throw std::invalid_argument(key + ": '" + text + "' is not an integer");
  }
  return static_cast<int>(value);
}

bool ParseBool(const std::string& key, const std::string& text) {
  if (text == "1" || text == "true" || text == "yes" || text == "on") {
    return true;
  }
  if (text == "0" || text == "false" || text == "no" || text == "off") {
    return false;
  }
  throw std::invalid_argument(key + ": '" + text +
                              "' is not a boolean (true/false, 1/0)");
}

}  // namespace

const std::vector<std::string>& DdpgConfigKeys() {
  static const std::vector<std::string> kKeys = {"actor_lr",
                                                 "critic_lr",
                                                 "gamma",
                                                 "reward_scale",
                                                 "tau",
                                                 "target_interval",
                                                 "replay_steps",
                                                 "batch_size",
                                                 "layer1",
                                                 "layer2",
                                                 "activation",
                                                 "memory_size",
                                                 "observation_steps",
                                                 "noise",
                                                 "noise_sigma",
                                                 "noise_theta"};
  return kKeys;
}

void SetDdpgConfigValue(DdpgConfig* c, const std::string& key,
                        const std::string& value) {
  if (key == "actor_lr") {
    c->actor_lr = ParseDouble(key, value);
  } else if (key == "critic_lr") {
    c->critic_lr = ParseDouble(key, value);
  } else if (key == "gamma") {
    c->gamma = ParseDouble(key, value);
  } else if (key == "reward_scale") {
    c->reward_scale = ParseDouble(key, value);
  } else if (key == "tau") {
    c->tau = ParseDouble(key, value);
  } else if (key == "target_interval") {
    c->target_interval = ParseInt(key, value);
  } else if (key == "replay_steps") {
    c->replay_steps = ParseInt(key, value);
  } else if (key == "batch_size") {
    c->batch_size = ParseInt(key, value);
  } else if (key == "layer1") {
    c->layer1 = ParseInt(key, value);
  } else if (key == "layer2") {
    c->layer2 = ParseInt(key, value);
  } else if (key == "activation") {
    try {
      c->activation = ParseActivation(value);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("activation: " + std::string(e.what()));
    }
  } else if (key == "memory_size") {
    c->memory_size = ParseInt(key, value);
  } else if (key == "observation_steps") {
    c->observation_steps = ParseInt(key, value);
  } else if (key == "noise") {
    if (value == "gaussian") {
      c->noise = NoiseKind::kGaussian;
    } else if (value == "ou") {
      c->noise = NoiseKind::kOu;
    } else {
      throw std::invalid_argument("noise: unknown kind '" + value +
                                  "' (accepted: gaussian, ou)");
    }
  } else if (key == "noise_sigma") {
    c->noise_sigma = ParseDouble(key, value);
  } else if (key == "noise_theta") {
    c->noise_theta = ParseDouble(key, value);
  } else if (key == "grl_target_init") {
    c->grl_target_init = ParseBool(key, value);
  } else {
    throw std::invalid_argument("unknown DDPG key '" + key + "'");
  }
}

std::string GetDdpgConfigValue(const DdpgConfig& c, const std::string& key) {
  if (key == "actor_lr") return Exact(c.actor_lr);
  if (key == "critic_lr") return Exact(c.critic_lr);
  if (key == "gamma") return Exact(c.gamma);
  if (key == "reward_scale") return Exact(c.reward_scale);
  if (key == "tau") return Exact(c.tau);
  if (key == "target_interval") return std::to_string(c.target_interval);
  if (key == "replay_steps") return std::to_string(c.replay_steps);
  if (key == "batch_size") return std::to_string(c.batch_size);
  if (key == "layer1") return std::to_string(c.layer1);
  if (key == "layer2") return std::to_string(c.layer2);
  if (key == "activation") return ActivationName(c.activation);
  if (key == "memory_size") return std::to_string(c.memory_size);
  if (key == "observation_steps") return std::to_string(c.observation_steps);
  if (key == "noise") return c.noise == NoiseKind::kOu ? "ou" : "gaussian";
  if (key == "noise_sigma") return Exact(c.noise_sigma);
  if (key == "noise_theta") return Exact(c.noise_theta);
  if (key == "grl_target_init") return c.grl_target_init ? "true" : "false";
  throw std::invalid_argument("unknown DDPG key '" + key + "'");
}

std::vector<std::pair<std::string, std::string>> DdpgConfigEntries(
    const DdpgConfig& config) {
  std::vector<std::pair<std::string, std::string>> entries;
  for (const auto& key : DdpgConfigKeys()) {
    entries.emplace_back(key, GetDdpgConfigValue(config, key));
  }
  entries.emplace_back("grl_target_init",
                       GetDdpgConfigValue(config, "grl_target_init"));
  return entries;
}

std::vector<std::string> Validate(const DdpgConfig& c) {
  std::vector<std::string> errors;
  auto real = [&](const char* key, double value, double lo, bool lo_open,
                  double hi, const char* range) {
    const bool ok = std::isfinite(value) &&
                    (lo_open ? value > lo : value >= lo) && value <= hi;
    if (!ok) {
      errors.push_back(std::string(key) + " = " + Exact(value) +
                       " is out of range (accepted: " + range + ")");
    }
  };
  auto integer = [&](const char* key, int value, int lo, int hi) {
    if (value < lo || value > hi) {
      errors.push_back(std::string(key) + " = " + std::to_string(value) +
                       " is out of range (accepted: integers " +
                       std::to_string(lo) + ".." + std::to_string(hi) + ")");
    }
  };
  // Learning rates above 1 only diverge, but they are accepted (up to 100):
  // a diverging member is what the ensemble must survive (it is excluded
  // and reported), and testing that needs one.
  real("actor_lr", c.actor_lr, 0, true, 100, "0 < actor_lr <= 100");
  real("critic_lr", c.critic_lr, 0, true, 100, "0 < critic_lr <= 100");
  real("gamma", c.gamma, 0, false, 1, "0 <= gamma <= 1");
  real("reward_scale", c.reward_scale, 0, true, 1e6, "0 < reward_scale <= 1e6");
  real("tau", c.tau, 0, true, 1, "0 < tau <= 1");
  integer("target_interval", c.target_interval, 1, 100000000);
  integer("replay_steps", c.replay_steps, 1, 1000000);
  integer("batch_size", c.batch_size, 1, 65536);
  integer("layer1", c.layer1, 1, 100000);
  integer("layer2", c.layer2, 1, 100000);
  integer("memory_size", c.memory_size, 1, 100000000);
  if (c.observation_steps < 1 || c.observation_steps > c.memory_size) {
    errors.push_back(
        "observation_steps = " + std::to_string(c.observation_steps) +
        " is out of range (accepted: integers 1..memory_size = " +
        std::to_string(c.memory_size) + ")");
  }
  real("noise_sigma", c.noise_sigma, 0, false, 1e6, "0 <= noise_sigma <= 1e6");
  real("noise_theta", c.noise_theta, 0, false, 1, "0 <= noise_theta <= 1");
  return errors;
}

void ValidateOrThrow(const DdpgConfig& config) {
  const auto errors = Validate(config);
  if (errors.empty()) return;
  std::string message = "invalid DDPG configuration:";
  for (const auto& e : errors) message += "\n  " + e;
  throw std::invalid_argument(message);
}

}  // namespace hbf
