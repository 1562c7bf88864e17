#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <utility>

#include <Eigen/Core>

#include "hbf/plant_command_t.hpp"
#include "hbf/plant_spec_t.hpp"
#include "hbf/plant_state_t.hpp"

namespace hbf {

/// The plant protocol's version this build speaks (plant_spec_t).
inline constexpr int kPlantProtocolVersion = 1;

/// Checks a plant's specification message (docs/plants.md): "" when it is
/// usable, else what is wrong, naming the field.
std::string CheckPlantSpec(const plant_spec_t& spec);

/// What became of the plant states hbf-sim heard.
struct PlantStateCounters {
  int64_t accepted = 0;
  int64_t repeats = 0;          // the accepted state again (a repeated command)
  int64_t wrong_width = 0;      // a width that differs from the spec
  int64_t non_finite = 0;       // NaN or infinity anywhere
  int64_t out_of_order = 0;     // seq below the last accepted state's
  int64_t stale = 0;            // for an older command, episode or step than
                                // the one awaited, or when none was awaited
  int64_t malformed = 0;        // contradictions: another plant's name, a start
                                // state with a transition, an applied action
                                // that is not the commanded one (lockstep)
  int64_t lost = 0;             // real time: states the sequence skipped
  int64_t held = 0;             // real time: ticks at which the plant held the
                                // previous action (its act came too late)
  int64_t forced_timeouts = 0;  // episodes hbf-sim ended at the declared
                                // time limit because the plant did not

  int64_t rejected() const {
    return wrong_width + non_finite + out_of_order + stale + malformed;
  }
};

/// hbf-sim's side of the plant protocol (docs/plants.md) as a state
/// machine: the clock is passed in, messages go in and out, no bus.
///
/// Join: the first usable spec of the wanted plant. Then per episode a
/// reset, answered by the start state (episode_step 0), and per step an
/// act: in lockstep the plant steps and answers it; in real time the plant
/// applies it at its next tick, and each tick's state is the next step
/// whether an act came or not. Every state is checked against what is
/// awaited before it is passed on; what fails is counted and dropped.
class PlantSession {
 public:
  struct Options {
    int64_t run_id = 0;
    std::string plant_name;          // "" = the first plant that joins
    bool realtime = false;           // run.mode = realtime
    int64_t tick_period_us = 0;      // real time: wall period of the ticks
    int64_t resend_us = 1'000'000;   // repeat an unanswered command
    int64_t timeout_us = 3'000'000;  // silence or no answer: lost
    int64_t seed = 0;                // run seed, sent with every reset
  };

  explicit PlantSession(Options options);

  /// The run seed sent with every reset.
  void SetSeed(int64_t seed) { options_.seed = seed; }
  /// Real time: the wall-clock period sent with every reset.
  void SetTickPeriodUs(int64_t period_us) {
    options_.tick_period_us = period_us;
  }

  // Joining.
  enum class SpecVerdict {
    kJoined,     // the first usable spec of the wanted plant
    kHeartbeat,  // the joined plant again, unchanged
    kIgnored,    // another plant, or one that serves another run
    kRejected,   // unusable, or the joined plant changed its spec (`*why`)
  };
  SpecVerdict OnSpec(const plant_spec_t& spec, int64_t now_us,
                     std::string* why);
  bool joined() const { return joined_; }
  const plant_spec_t& spec() const { return spec_; }
  int64_t rejected_specs() const { return rejected_specs_; }
  /// Why the last spec was rejected ("" when none was).
  const std::string& last_spec_error() const { return last_spec_error_; }

  // Commands. Each returns the message to publish.
  plant_command_t Reset(bool test, int episode, int64_t now_us);
  /// The action for the newest state.
  plant_command_t Act(const Eigen::VectorXd& action, int64_t now_us);
  /// Real time: no act was sent for the newest state (the deadline was
  /// missed); the plant's next tick is awaited all the same.
  void AwaitNextTick(int64_t now_us);
  plant_command_t Stop(int64_t now_us);
  bool awaiting() const { return awaiting_; }
  const plant_command_t& last_command() const { return command_; }

  // States.
  enum class StateVerdict { kAccepted, kRepeat, kQueued, kRejected };
  /// A state heard at `now_us`. In real time a state of the current
  /// episode that comes before it is awaited is queued (kQueued) and taken
  /// when it is.
  StateVerdict OnState(const plant_state_t& state, int64_t now_us,
                       std::string* why);
  /// True once the awaited state came; state() is it.
  bool arrived() const { return arrived_; }
  const plant_state_t& state() const { return state_; }
  /// When state() was heard (monotonic µs).
  int64_t state_heard_us() const { return state_heard_us_; }
  /// Why the last state was rejected ("" when none was).
  const std::string& last_state_error() const { return last_state_error_; }

  enum class Wait { kWaiting, kArrived, kResend, kLost };
  /// What the wait for the plant does now: kResend asks for
  /// last_command() to be published again.
  Wait Poll(int64_t now_us);
  /// Why the plant counts as lost (after Poll() said kLost).
  std::string LostReason(int64_t now_us) const;
  /// hbf-sim's own loop stood still for `gap_us` (stopped or starved): the
  /// plant's silence meanwhile is not the plant's.
  void Paused(int64_t gap_us);

  const PlantStateCounters& counters() const { return counters_; }
  int64_t resent_commands() const { return resent_; }
  /// The time limit forced an end the plant did not declare.
  void CountForcedTimeout() { counters_.forced_timeouts++; }

 private:
  enum class Awaited { kNone, kStart, kNext };
  plant_command_t MakeCommand(int8_t kind, int64_t now_us);
  // Why a state is refused: the counter it counts in and the reason; no
  // counter = acceptable.
  struct Refusal {
    int64_t PlantStateCounters::*counter = nullptr;
    std::string why;
  };
  // Checks `state` against the spec and what is awaited.
  Refusal Check(const plant_state_t& state) const;
  StateVerdict Take(const plant_state_t& state, int64_t now_us,
                    std::string* why);
  void StartAwaiting(Awaited what, int64_t now_us);

  Options options_;
  bool joined_ = false;
  plant_spec_t spec_;
  int64_t rejected_specs_ = 0;
  std::string last_spec_error_;
  int64_t last_heard_us_ = 0;

  plant_command_t command_;
  int64_t next_command_seq_ = 0;
  int64_t reset_seq_ = -1;  // the current episode's reset
  int32_t episode_ = -1;
  bool awaiting_ = false;
  Awaited awaited_ = Awaited::kNone;
  int64_t awaited_since_us_ = 0;
  int64_t last_sent_us_ = 0;
  int64_t resent_ = 0;
  Eigen::VectorXd commanded_;  // lockstep: the action awaited in the answer

  bool arrived_ = false;
  plant_state_t state_;
  bool have_state_ = false;  // state_ holds an accepted state
  int64_t state_heard_us_ = 0;
  std::string last_state_error_;
  // Real time: states of the episode that came before they were awaited.
  std::deque<std::pair<plant_state_t, int64_t>> early_;
  PlantStateCounters counters_;
};

}  // namespace hbf
