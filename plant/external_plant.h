#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include "common/lcm_bus.h"
#include "run/plant_session.h"
#include "sim/environment.h"
#include "sim/observation_encoding.h"

namespace hbf {

/// The plant could not be joined, was lost, or the wait for it was stopped.
class PlantError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An environment that is a process of its own (run.env = external,
/// docs/plants.md): every Reset and Step is a command over LCM, answered by
/// the plant's state, which is checked (PlantSession) before anything of
/// it is used. Lockstep: the plant steps when commanded. Real time: the
/// plant ticks on its own clock; Step() sends the action only when it was
/// decided in time (SetNextActionFresh) and returns the next tick's state,
/// with the action the plant says it executed.
class ExternalPlant final : public Environment {
 public:
  /// Serves the bus for at most `timeout_us` (and does the caller's
  /// housekeeping); returns false when the wait must end (a stop).
  using Serve = std::function<bool(int64_t timeout_us)>;

  /// `bus` must outlive this object; `log_prefix` starts its messages
  /// ("[sim]").
  ExternalPlant(LcmBus* bus, PlantSession::Options options, Serve serve,
                std::string log_prefix);

  /// Waits for the plant's spec until `deadline_us` (monotonic). Throws
  /// PlantError saying why none could be joined; `timeout_name` names the
  /// limit in it (e.g. "run.start_timeout_s").
  void Join(int64_t deadline_us, const std::string& timeout_name);

  const EnvSpec& Spec() const override { return spec_; }
  /// The seed travels with every reset; the plant seeds itself once.
  void Seed(uint64_t seed) override;
  void Reset(bool test_episode) override;
  StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& action) override;
  Eigen::VectorXd State() const override;
  Eigen::VectorXd Observation() const override;
  Eigen::VectorXd EncodedObservation() const override;
  int EpisodeStep() const override;

  /// Real time: whether the action of the next Step() was decided by the
  /// deadline (it is sent) or not (nothing is sent: the plant holds).
  void SetNextActionFresh(bool fresh) { next_action_fresh_ = fresh; }
  /// When the current state was heard (monotonic µs), and how late the
  /// plant says its tick was.
  int64_t state_heard_us() const { return session_.state_heard_us(); }
  int64_t tick_late_us() const { return session_.state().tick_late_us; }

  /// Real time: the wall-clock period the plant is told to tick at.
  void SetTickPeriodUs(int64_t period_us) {
    session_.SetTickPeriodUs(period_us);
  }
  /// hbf-sim stood still for `gap_us`: not the plant's silence.
  void Paused(int64_t gap_us) { session_.Paused(gap_us); }
  /// Tells the plant the run ended (three times: no answer comes).
  void Stop();

  const PlantSession& session() const { return session_; }
  /// One line for the summary: the plant's name, states accepted and
  /// refused by reason, commands repeated.
  std::string Describe() const;

 private:
  void Subscribe();
  void Publish(plant_command_t command);
  // Waits for the answer to the command just sent.
  void AwaitState(const char* what);
  void Report(const std::string& refusal);

  LcmBus* bus_;
  PlantSession session_;
  Serve serve_;
  std::string prefix_;
  EnvSpec spec_;
  std::optional<ObservationEncoding> encoding_;
  int episode_ = -1;
  bool next_action_fresh_ = true;
  int64_t refusals_printed_ = 0;
};

}  // namespace hbf
