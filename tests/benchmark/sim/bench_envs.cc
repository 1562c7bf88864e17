// Environment steps per second for each environment: one Step (random
// action in the declared bounds) plus the encoded observation the networks
// would read, with a Reset whenever an episode ends. Usage:
//   bench_envs [seconds per environment, default 2]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "common/random.h"
#include "sim/env_factory.h"
#include "sim/mujoco_model.h"

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 2.0;
  hbf::EnvOptions options;  // the installed half-cheetah model
  std::printf("MuJoCo %s; %.1f s per environment\n",
              hbf::MujocoVersion().c_str(), seconds);
  std::printf("%-18s %12s %10s %14s %12s\n", "environment", "steps/s",
              "us/step", "episodes", "checksum");
  for (const std::string& name : hbf::EnvironmentNames()) {
    const std::unique_ptr<hbf::Environment> env =
        hbf::MakeEnvironment(name, options);
    const hbf::EnvSpec& spec = env->Spec();
    hbf::Rng rng(1);
    env->Seed(1);
    env->Reset(false);
    Eigen::VectorXd action(spec.action_dim);
    double checksum = 0;  // keeps the work observable
    long steps = 0, episodes = 0;
    const auto start = std::chrono::steady_clock::now();
    double elapsed = 0;
    while (elapsed < seconds) {
      for (int k = 0; k < 1000; ++k) {
        for (int i = 0; i < spec.action_dim; ++i) {
          action[i] = rng.Uniform(spec.action_min[i], spec.action_max[i]);
        }
        const hbf::StepResult r = env->Step(action);
        checksum += r.reward + env->EncodedObservation()[0];
        ++steps;
        if (r.absorbing || r.timeout) {
          env->Reset(false);
          ++episodes;
        }
      }
      elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                              start)
                    .count();
    }
    std::printf("%-18s %12.0f %10.2f %14ld %12.4g\n", name.c_str(),
                steps / elapsed, 1e6 * elapsed / steps, episodes, checksum);
  }
  return 0;
}
