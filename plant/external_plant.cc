#include "plant/external_plant.h"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "common/channels.h"
#include "common/clock.h"
#include "plant/plant_spec.h"
#include "sim/action_limits.h"

namespace hbf {

namespace {

constexpr int64_t kServeSliceUs = 20'000;
// Refusals printed in full; later ones are only counted (the summary has
// them all).
constexpr int64_t kRefusalsPrinted = 10;

}  // namespace

ExternalPlant::ExternalPlant(LcmBus* bus, PlantSession::Options options,
                             Serve serve, std::string log_prefix)
    : bus_(bus),
      session_(std::move(options)),
      serve_(std::move(serve)),
      prefix_(std::move(log_prefix)) {
  Subscribe();
}

void ExternalPlant::Subscribe() {
  // A plant that has not been commanded yet sends run_id 0: its spec is
  // not run-filtered (PlantSession ignores those of other runs).
  bus_->Subscribe<plant_spec_t>(
      kPlantSpecChannel,
      [this](const plant_spec_t& msg, const std::string&) {
        std::string why;
        if (session_.OnSpec(msg, MonotonicMicros(), &why) ==
            PlantSession::SpecVerdict::kRejected) {
          Report(why);
        }
      },
      /*filter_run=*/false);
  // The plant's state is the control path: read by this thread itself.
  bus_->SubscribeDirect<plant_state_t>(
      kPlantStateChannel, [this](const plant_state_t& msg, const std::string&) {
        std::string why;
        if (session_.OnState(msg, MonotonicMicros(), &why) ==
            PlantSession::StateVerdict::kRejected) {
          Report("refused " + why);
        }
      });
}

void ExternalPlant::Report(const std::string& refusal) {
  if (refusals_printed_++ >= kRefusalsPrinted) return;
  std::fprintf(stderr, "%s plant: %s%s\n", prefix_.c_str(), refusal.c_str(),
               refusals_printed_ == kRefusalsPrinted
                   ? " (further refusals are only counted)"
                   : "");
}

void ExternalPlant::Join(int64_t deadline_us, const std::string& timeout_name) {
  while (!session_.joined()) {
    const int64_t left = deadline_us - MonotonicMicros();
    if (left <= 0) {
      std::string why = "no plant joined within " + timeout_name;
      if (!session_.last_spec_error().empty()) {
        why += "; refused: " + session_.last_spec_error();
      }
      throw PlantError(why);
    }
    if (!serve_(std::min(left, kServeSliceUs))) {
      throw PlantError("stopped while waiting for the plant");
    }
  }
  const plant_spec_t& spec = session_.spec();
  spec_ = PlantEnvSpec(spec);
  encoding_ = PlantObservationEncoding(spec);
}

void ExternalPlant::Seed(uint64_t seed) {
  session_.SetSeed(static_cast<int64_t>(seed));
}

void ExternalPlant::Publish(plant_command_t command) {
  command.utime = WallMicros();
  bus_->Publish(kPlantCommandChannel, command);
}

void ExternalPlant::AwaitState(const char* what) {
  while (true) {
    const PlantSession::Wait wait = session_.Poll(MonotonicMicros());
    if (wait == PlantSession::Wait::kArrived) return;
    if (wait == PlantSession::Wait::kLost) {
      throw PlantError(session_.LostReason(MonotonicMicros()) + " (" + what +
                       ")");
    }
    if (wait == PlantSession::Wait::kResend) Publish(session_.last_command());
    if (!serve_(kServeSliceUs)) {
      throw PlantError(std::string("stopped while waiting for the plant (") +
                       what + ")");
    }
  }
}

void ExternalPlant::Reset(bool test_episode) {
  ++episode_;
  Publish(session_.Reset(test_episode, episode_, MonotonicMicros()));
  AwaitState("start state");
}

StepResult ExternalPlant::Step(
    const Eigen::Ref<const Eigen::VectorXd>& action) {
  const bool realtime = session_.last_command().realtime;
  // The action comes rounded to float32 (the wire of step_t and
  // final_action_t): a bound that float32 cannot hold (0.1) may be
  // exceeded by the rounding, which the plant would refuse. Into the bounds
  // again, in double.
  const Eigen::VectorXd sent = ClampToBounds(spec_, action);
  if (!realtime || next_action_fresh_) {
    Publish(session_.Act(sent, MonotonicMicros()));
  } else {
    session_.AwaitNextTick(MonotonicMicros());
  }
  next_action_fresh_ = true;
  AwaitState("next state");
  const plant_state_t& s = session_.state();
  StepResult result;
  result.reward = s.reward;
  result.absorbing = s.absorbing;
  result.timeout = s.timeout;
  if (!s.absorbing && !s.timeout && s.episode_step >= spec_.max_episode_steps) {
    // The declared time limit holds whether or not the plant keeps it.
    result.timeout = true;
    session_.CountForcedTimeout();
  }
  if (realtime) {
    result.applied_action = FromWire(s.applied_action);
  } else if (sent != action) {
    result.applied_action = sent;
  }
  return result;
}

Eigen::VectorXd ExternalPlant::State() const {
  return FromWire(session_.state().state);
}

Eigen::VectorXd ExternalPlant::Observation() const {
  return FromWire(session_.state().observation);
}

Eigen::VectorXd ExternalPlant::EncodedObservation() const {
  const Eigen::VectorXd obs = Observation();
  return encoding_ ? encoding_->Encode(obs) : obs;
}

int ExternalPlant::EpisodeStep() const { return session_.state().episode_step; }

void ExternalPlant::Stop() {
  if (!session_.joined()) return;
  const plant_command_t stop = session_.Stop(MonotonicMicros());
  for (int i = 0; i < 3; ++i) Publish(stop);
}

std::string ExternalPlant::Describe() const {
  const PlantStateCounters& c = session_.counters();
  char text[512];
  std::snprintf(
      text, sizeof(text),
      "plant %s: %lld states accepted, %lld refused (%lld wrong widths, "
      "%lld NaN/inf, %lld out of order, %lld stale, %lld malformed), %lld "
      "repeats, %lld lost, %lld held actions, %lld forced time limits, "
      "%lld commands resent, %lld specs refused",
      session_.spec().name.c_str(), static_cast<long long>(c.accepted),
      static_cast<long long>(c.rejected()),
      static_cast<long long>(c.wrong_width),
      static_cast<long long>(c.non_finite),
      static_cast<long long>(c.out_of_order), static_cast<long long>(c.stale),
      static_cast<long long>(c.malformed), static_cast<long long>(c.repeats),
      static_cast<long long>(c.lost), static_cast<long long>(c.held),
      static_cast<long long>(c.forced_timeouts),
      static_cast<long long>(session_.resent_commands()),
      static_cast<long long>(session_.rejected_specs()));
  return text;
}

}  // namespace hbf
