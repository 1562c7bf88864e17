#include "plant/plant_server.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>
#include <vector>

#include "common/channels.h"
#include "common/clock.h"
#include "common/lcm_bus.h"
#include "common/process_main.h"
#include "common/signals.h"
#include "common/thread_priority.h"
#include "hbf/plant_command_t.hpp"
#include "hbf/plant_spec_t.hpp"
#include "hbf/plant_state_t.hpp"
#include "hbf/run_announce_t.hpp"
#include "plant/plant_spec.h"
#include "run/plant_session.h"

namespace hbf {

namespace {

constexpr int64_t kSpecPeriodUs = 1'000'000;
constexpr int64_t kServeSliceUs = 20'000;
constexpr int64_t kRefusalsPrinted = 10;

}  // namespace

class PlantServer::Impl {
 public:
  Impl(Plant* plant, PlantServerOptions options)
      : plant_(plant), options_(std::move(options)) {}

  int Run();

 private:
  void OnCommand(const plant_command_t& c);
  // "" when `c` may be executed; else why not.
  std::string CheckCommand(const plant_command_t& c) const;
  void OnReset(const plant_command_t& c);
  void OnAct(const plant_command_t& c);
  void Tick(int64_t now_us);
  void Publish(const PlantOutput& out, bool has_transition,
               const Eigen::VectorXd& applied, bool held, int64_t late_us);
  void PublishSpec(int64_t now_us);
  void Refuse(const std::string& why);

  Plant* plant_;
  PlantServerOptions options_;
  std::unique_ptr<LcmBus> bus_;
  plant_spec_t spec_;
  PlantDescription description_;
  Eigen::VectorXd safe_action_;

  int64_t spec_seq_ = 0;
  int64_t next_spec_us_ = 0;
  int64_t run_id_ = 0;  // bound run, 0 = none
  int64_t sim_heard_us_ = 0;
  bool seeded_ = false;
  int64_t seed_ = 0;
  int64_t last_command_seq_ = -1;
  bool ended_ = false;  // the bound run sent its stop
  bool sim_lost_ = false;

  // The current episode.
  bool in_episode_ = false;  // reset, not yet ended
  int32_t episode_ = 0;
  int32_t episode_step_ = 0;
  int64_t state_seq_ = -1;  // the last state published
  plant_state_t last_state_;
  bool have_last_state_ = false;
  int64_t answered_seq_ = -1;  // command the last state answered / applied

  // Real time.
  bool realtime_ = false;
  bool priority_raised_ = false;
  int64_t period_us_ = 0;
  int64_t next_tick_us_ = 0;
  Eigen::VectorXd held_action_;
  bool has_pending_ = false;
  Eigen::VectorXd pending_action_;
  int64_t pending_seq_ = -1;
  int64_t late_acts_ = 0;
  int64_t held_ticks_ = 0;
  int64_t skipped_ticks_ = 0;

  int64_t refused_ = 0;
  int64_t foreign_ = 0;
};

PlantServer::PlantServer(Plant* plant, PlantServerOptions options)
    : impl_(std::make_unique<Impl>(plant, std::move(options))) {}

PlantServer::~PlantServer() = default;

int PlantServer::Run() { return impl_->Run(); }

void PlantServer::Impl::Refuse(const std::string& why) {
  if (refused_++ < kRefusalsPrinted) {
    std::fprintf(stderr, "%s refused a command: %s\n",
                 options_.log_prefix.c_str(), why.c_str());
  }
}

std::string PlantServer::Impl::CheckCommand(const plant_command_t& c) const {
  if (c.kind != plant_command_t::RESET && c.kind != plant_command_t::ACT &&
      c.kind != plant_command_t::STOP) {
    return "command " + std::to_string(c.seq) + ": unknown kind " +
           std::to_string(c.kind);
  }
  if (c.kind == plant_command_t::RESET && c.realtime &&
      (c.tick_period_us < 100 || c.tick_period_us > 100'000'000)) {
    return "reset " + std::to_string(c.seq) + ": tick_period_us " +
           std::to_string(c.tick_period_us) + " is not in 100..1e8";
  }
  if (c.kind != plant_command_t::ACT) return "";
  if (c.action_dim != spec_.action_dim) {
    return "act " + std::to_string(c.seq) + ": action_dim " +
           std::to_string(c.action_dim) + ", the plant's is " +
           std::to_string(spec_.action_dim);
  }
  for (int i = 0; i < c.action_dim; ++i) {
    const double a = c.action[static_cast<size_t>(i)];
    if (!std::isfinite(a)) {
      return "act " + std::to_string(c.seq) + ": a NaN or infinite action";
    }
    if (a < description_.action_min[i] || a > description_.action_max[i]) {
      return "act " + std::to_string(c.seq) + ": action " + std::to_string(a) +
             " of dimension " + std::to_string(i) + " is out of bounds";
    }
  }
  return "";
}

void PlantServer::Impl::OnCommand(const plant_command_t& c) {
  if (c.plant != spec_.name) return;  // for another plant
  if (run_id_ != 0 && c.run_id != run_id_) {
    foreign_++;
    return;
  }
  if (c.run_id <= 0) {
    Refuse("command " + std::to_string(c.seq) + ": run_id " +
           std::to_string(c.run_id));
    return;
  }
  if (c.seq <= last_command_seq_) {
    if (c.seq != last_command_seq_ || c.kind == plant_command_t::STOP) return;
    if (c.kind == plant_command_t::RESET && c.realtime && in_episode_ &&
        episode_step_ > 0) {
      // Real time: the start state was lost and the plant has ticked on
      // since; the sim still awaits a start: begin the episode again.
      OnReset(c);
      return;
    }
    // A repeat (the answer was lost): the same answer again, never a
    // second step.
    if (have_last_state_ && answered_seq_ == c.seq &&
        (!c.realtime || episode_step_ == 0)) {
      last_state_.utime = WallMicros();
      bus_->Publish(kPlantStateChannel, last_state_);
    }
    return;
  }
  const std::string error = CheckCommand(c);
  if (!error.empty()) {
    Refuse(error);
    return;
  }
  if (run_id_ == 0) {
    run_id_ = c.run_id;
    sim_heard_us_ = MonotonicMicros();
    std::fprintf(stderr, "%s serving run %lld (%s)\n",
                 options_.log_prefix.c_str(), static_cast<long long>(run_id_),
                 c.realtime ? "real time" : "lockstep");
    PublishSpec(MonotonicMicros());
  }
  last_command_seq_ = c.seq;
  sim_heard_us_ = MonotonicMicros();
  if (c.kind == plant_command_t::STOP) {
    in_episode_ = false;
    ended_ = true;
    return;
  }
  if (c.kind == plant_command_t::RESET) {
    OnReset(c);
  } else {
    OnAct(c);
  }
}

void PlantServer::Impl::OnReset(const plant_command_t& c) {
  if (!seeded_ || c.seed != seed_) {
    plant_->Seed(c.seed);
    seed_ = c.seed;
    seeded_ = true;
  }
  realtime_ = c.realtime;
  period_us_ = c.tick_period_us;
  if (realtime_ && options_.realtime_priority && !priority_raised_) {
    // The tick loop is the run's clock: above every other process of the
    // run (LCM's receive thread too, where the command passes through it).
    priority_raised_ = true;
    const std::string tick = MakeProcessRealtime(kPlantFifoPriority).what;
    std::fprintf(stderr, "%s tick loop: %s; %s\n", options_.log_prefix.c_str(),
                 tick.c_str(),
                 ConfigureRealtimeReceive(bus_.get(), true).c_str());
  }
  episode_ = c.episode;
  episode_step_ = 0;
  in_episode_ = true;
  answered_seq_ = c.seq;
  has_pending_ = false;
  held_action_ = safe_action_;
  const PlantOutput out = plant_->Reset(c.test);
  Publish(out, false, safe_action_, false, 0);
  if (realtime_) next_tick_us_ = MonotonicMicros() + period_us_;
}

void PlantServer::Impl::OnAct(const plant_command_t& c) {
  if (!in_episode_ || c.state_seq != state_seq_) {
    late_acts_++;  // for a state that is not the newest: never applied
    return;
  }
  Eigen::VectorXd action(c.action_dim);
  for (int i = 0; i < c.action_dim; ++i) {
    action[i] = c.action[static_cast<size_t>(i)];
  }
  if (realtime_) {
    has_pending_ = true;
    pending_action_ = action;
    pending_seq_ = c.seq;
    return;
  }
  answered_seq_ = c.seq;
  episode_step_++;
  const PlantOutput out = plant_->Step(action);
  Publish(out, true, action, false, 0);
}

void PlantServer::Impl::Tick(int64_t now_us) {
  const int64_t late = now_us - next_tick_us_;
  const bool held = !has_pending_;
  const Eigen::VectorXd action = held ? held_action_ : pending_action_;
  if (held) {
    held_ticks_++;
  } else {
    answered_seq_ = pending_seq_;
  }
  has_pending_ = false;
  held_action_ = action;
  episode_step_++;
  const PlantOutput out = plant_->Step(action);
  Publish(out, true, action, held, late);
  next_tick_us_ += period_us_;
  if (now_us > next_tick_us_) {
    // More than a period late: the missed ticks are skipped, not caught up.
    const int64_t missed = (now_us - next_tick_us_) / period_us_ + 1;
    skipped_ticks_ += missed;
    next_tick_us_ += missed * period_us_;
  }
}

void PlantServer::Impl::Publish(const PlantOutput& out, bool has_transition,
                                const Eigen::VectorXd& applied, bool held,
                                int64_t late_us) {
  plant_state_t s{};
  s.utime = WallMicros();
  s.run_id = run_id_;
  s.seq = ++state_seq_;
  s.command_seq = answered_seq_;
  s.plant = spec_.name;
  s.plant_time_us = MonotonicMicros();
  s.tick_late_us = late_us;
  s.episode = episode_;
  s.episode_step = episode_step_;
  s.has_transition = has_transition;
  s.reward = has_transition ? out.reward : 0.0;
  s.absorbing = has_transition && out.absorbing;
  s.timeout = has_transition && out.timeout;
  s.action_held = held;
  s.action_dim = spec_.action_dim;
  s.applied_action = ToWire(applied);
  s.observation_dim = spec_.observation_dim;
  s.observation = ToWire(out.observation);
  s.state_dim = spec_.state_dim;
  s.state = ToWire(out.state);
  if (s.observation.size() != static_cast<size_t>(s.observation_dim) ||
      s.state.size() != static_cast<size_t>(s.state_dim) ||
      s.applied_action.size() != static_cast<size_t>(s.action_dim)) {
    throw std::logic_error(
        "the plant returned an observation or state of "
        "a width other than it declared");
  }
  if (s.absorbing || s.timeout) in_episode_ = false;
  last_state_ = s;
  have_last_state_ = true;
  bus_->Publish(kPlantStateChannel, s);
}

void PlantServer::Impl::PublishSpec(int64_t now_us) {
  spec_.utime = WallMicros();
  spec_.run_id = run_id_;
  spec_.seq = spec_seq_++;
  bus_->Publish(kPlantSpecChannel, spec_);
  next_spec_us_ = now_us + kSpecPeriodUs;
}

int PlantServer::Impl::Run() {
  description_ = plant_->Describe();
  spec_ = ToPlantSpec(description_);
  const std::string error = CheckPlantSpec(spec_);
  if (!error.empty()) {
    throw std::invalid_argument("the plant's description: " + error);
  }
  // Zero clamped into the bounds; a plain loop (GCC 12 warns falsely
  // about Eigen's vectorised min/max).
  safe_action_ = Eigen::VectorXd::Zero(spec_.action_dim);
  for (int i = 0; i < spec_.action_dim; ++i) {
    safe_action_[i] = std::min(std::max(0.0, description_.action_min[i]),
                               description_.action_max[i]);
  }
  bus_ = OpenBus(options_.bus, options_.log_prefix);
  // The command is the control path: read by this thread itself.
  bus_->SubscribeDirect<plant_command_t>(
      kPlantCommandChannel,
      [this](const plant_command_t& c, const std::string&) { OnCommand(c); },
      /*filter_run=*/false);
  bus_->Subscribe<run_announce_t>(
      kRunChannel,
      [this](const run_announce_t& a, const std::string&) {
        if (run_id_ != 0 && a.run_id == run_id_) {
          sim_heard_us_ = MonotonicMicros();
        }
      },
      /*filter_run=*/false);
  std::fprintf(stderr, "%s plant %s ready on %s\n", options_.log_prefix.c_str(),
               spec_.name.c_str(), bus_->url().c_str());
  const int64_t sim_timeout_us =
      static_cast<int64_t>(options_.sim_timeout_s * 1e6);
  int code = kExitOk;
  while (true) {
    if (StopRequested()) {
      code = kExitStopped;
      break;
    }
    int64_t now = MonotonicMicros();
    if (now >= next_spec_us_) PublishSpec(now);
    if (realtime_ && in_episode_ && now >= next_tick_us_) {
      Tick(now);
      now = MonotonicMicros();
    }
    if (ended_) {
      const BusCounters& bus = bus_->counters();
      std::fprintf(stderr,
                   "%s run %lld ended: %lld states sent, %lld commands "
                   "refused; real time: %lld held ticks, %lld late acts, "
                   "%lld skipped ticks; bus: %lld undecodable, %lld "
                   "foreign-run, %lld unauthenticated\n",
                   options_.log_prefix.c_str(), static_cast<long long>(run_id_),
                   static_cast<long long>(state_seq_ + 1),
                   static_cast<long long>(refused_),
                   static_cast<long long>(held_ticks_),
                   static_cast<long long>(late_acts_),
                   static_cast<long long>(skipped_ticks_),
                   static_cast<long long>(bus.decode_errors.load()),
                   static_cast<long long>(bus.foreign_run.load()),
                   static_cast<long long>(bus.unauthenticated.load()));
      if (options_.serve_one_run) break;
      ended_ = false;
      run_id_ = 0;
      last_command_seq_ = -1;
      seeded_ = false;
      realtime_ = false;
    }
    if (run_id_ != 0 && now - sim_heard_us_ > sim_timeout_us) {
      std::fprintf(stderr,
                   "%s the sim of run %lld is silent for %.1f s: "
                   "lost\n",
                   options_.log_prefix.c_str(), static_cast<long long>(run_id_),
                   (now - sim_heard_us_) * 1e-6);
      code = kExitFailure;
      break;
    }
    int64_t wait = std::min(kServeSliceUs, next_spec_us_ - now);
    if (realtime_ && in_episode_) wait = std::min(wait, next_tick_us_ - now);
    bus_->HandleTimeoutUs(std::max<int64_t>(0, wait));
  }
  return code;
}

}  // namespace hbf
