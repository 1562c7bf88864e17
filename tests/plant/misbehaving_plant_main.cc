// A lockstep pendulum plant that misbehaves on purpose, for the tests of
// how hbf-sim treats bad plants (tests/plant/plant_run_test.cc):
//   misbehaving_plant --lcm-url URL --fault FAULT [--every N]
// FAULT is one of
//   none         a correct plant (the baseline)
//   nan          every Nth answer is first sent with a NaN observation
//   wide         every Nth answer is first sent with an extra observation
//   old          every Nth answer is first sent answering the previous
//                command
//   out_of_order every Nth answer is first sent with a seq below the last
//   nan_always   every answer carries a NaN reward (never usable)
//   die          the process ends abruptly (no stop, no goodbye) after N
//                answers
//   bad_spec     announces a spec whose action bounds are inverted
// In the first four, the good answer follows the bad one at once: a sim
// that refuses the bad one runs exactly as with a correct plant.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

#include "common/channels.h"
#include "common/clock.h"
#include "common/lcm_bus.h"
#include "common/signals.h"
#include "hbf/plant_command_t.hpp"
#include "hbf/plant_spec_t.hpp"
#include "hbf/plant_state_t.hpp"
#include "plant/environment_plant.h"
#include "plant/plant_spec.h"
#include "sim/pendulum.h"

namespace hbf {
namespace {

class MisbehavingPlant {
 public:
  MisbehavingPlant(const std::string& url, std::string fault, int every)
      : bus_(url),
        plant_(std::make_unique<Pendulum>(), "pendulum"),
        fault_(std::move(fault)),
        every_(every) {
    spec_ = ToPlantSpec(plant_.Describe());
    if (fault_ == "bad_spec") std::swap(spec_.action_min, spec_.action_max);
    bus_.Subscribe<plant_command_t>(
        kPlantCommandChannel,
        [this](const plant_command_t& c, const std::string&) { OnCommand(c); },
        /*filter_run=*/false);
  }

  int Run() {
    int64_t next_spec = 0;
    while (!StopRequested() && !stopped_) {
      if (MonotonicMicros() >= next_spec) {
        spec_.utime = WallMicros();
        spec_.run_id = run_id_;
        spec_.seq++;
        bus_.Publish(kPlantSpecChannel, spec_);
        next_spec = MonotonicMicros() + 1'000'000;
      }
      bus_.HandleTimeout(20);
    }
    return 0;
  }

 private:
  void OnCommand(const plant_command_t& c) {
    if (c.plant != spec_.name) return;
    if (c.kind == plant_command_t::STOP) {
      stopped_ = true;
      return;
    }
    run_id_ = c.run_id;
    if (c.seq == last_seq_) {  // a repeat: the same good answer again
      bus_.Publish(kPlantStateChannel, last_);
      return;
    }
    last_seq_ = c.seq;
    PlantOutput out;
    Eigen::VectorXd applied = Eigen::VectorXd::Zero(1);
    if (c.kind == plant_command_t::RESET) {
      if (!seeded_) plant_.Seed(c.seed);
      seeded_ = true;
      out = plant_.Reset(c.test);
      episode_ = c.episode;
      episode_step_ = 0;
    } else {
      applied[0] = c.action[0];
      out = plant_.Step(applied);
      episode_step_++;
    }
    plant_state_t s{};
    s.run_id = c.run_id;
    s.command_seq = c.seq;
    s.plant = spec_.name;
    s.plant_time_us = MonotonicMicros();
    s.episode = episode_;
    s.episode_step = episode_step_;
    s.has_transition = episode_step_ > 0;
    s.reward = s.has_transition ? out.reward : 0;
    s.absorbing = s.has_transition && out.absorbing;
    s.timeout = s.has_transition && out.timeout;
    s.action_dim = 1;
    s.applied_action = {applied[0]};
    s.observation_dim = spec_.observation_dim;
    s.observation.assign(out.observation.data(),
                         out.observation.data() + out.observation.size());
    s.state_dim = spec_.state_dim;
    s.state.assign(out.state.data(), out.state.data() + out.state.size());
    answers_++;
    if (fault_ == "die" && answers_ > every_) _exit(1);
    if (every_ > 0 && answers_ % every_ == 0) SendBad(s);
    if (fault_ == "nan_always") {
      s.reward = std::numeric_limits<double>::quiet_NaN();
    }
    s.utime = WallMicros();
    s.seq = ++seq_;
    last_ = s;
    bus_.Publish(kPlantStateChannel, s);
  }

  void SendBad(const plant_state_t& good) {
    plant_state_t bad = good;
    bad.utime = WallMicros();
    bad.seq = ++seq_;
    if (fault_ == "nan") {
      bad.observation[0] = std::numeric_limits<double>::quiet_NaN();
    } else if (fault_ == "wide") {
      bad.observation_dim++;
      bad.observation.push_back(0.5);
    } else if (fault_ == "old") {
      bad.command_seq--;
    } else if (fault_ == "out_of_order") {
      bad.seq = seq_ - 5;
    } else {
      return;
    }
    bus_.Publish(kPlantStateChannel, bad);
  }

  LcmBus bus_;
  EnvironmentPlant plant_;
  std::string fault_;
  int every_;
  plant_spec_t spec_;
  int64_t run_id_ = 0;
  int64_t last_seq_ = -1;
  int64_t seq_ = 100;
  plant_state_t last_;
  bool seeded_ = false;
  bool stopped_ = false;
  int32_t episode_ = 0;
  int32_t episode_step_ = 0;
  int answers_ = 0;
};

}  // namespace
}  // namespace hbf

int main(int argc, char** argv) {
  std::string url;
  std::string fault;
  int every = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--lcm-url") == 0) url = argv[i + 1];
    if (std::strcmp(argv[i], "--fault") == 0) fault = argv[i + 1];
    if (std::strcmp(argv[i], "--every") == 0) every = std::atoi(argv[i + 1]);
  }
  const std::string faults =
      " none nan wide old out_of_order nan_always die bad_spec ";
  if (url.empty() || faults.find(" " + fault + " ") == std::string::npos) {
    std::fprintf(stderr,
                 "usage: misbehaving_plant --lcm-url URL --fault "
                 "FAULT [--every N]\n");
    return 2;
  }
  hbf::InstallStopHandlers();
  hbf::MisbehavingPlant plant(url, fault, every);
  return plant.Run();
}
