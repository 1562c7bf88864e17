#include "run/plant_session.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "common/channels.h"

namespace hbf {

namespace {

// A real time plant may tick ahead of hbf-sim by this many states before
// the oldest are dropped (counted lost).
constexpr size_t kMaxEarlyStates = 64;

bool AllFinite(const std::vector<double>& values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

bool IsPlantNameChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
         (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
}

std::string Int(int64_t v) { return std::to_string(v); }

}  // namespace

std::string CheckPlantSpec(const plant_spec_t& spec) {
  if (spec.protocol_version != kPlantProtocolVersion) {
    return "protocol_version " + Int(spec.protocol_version) +
           " (this hbf speaks " + Int(kPlantProtocolVersion) + ")";
  }
  if (spec.name.empty() || spec.name.size() > 64) {
    return "name must have 1 to 64 characters";
  }
  for (char c : spec.name) {
    if (!IsPlantNameChar(c)) {
      return "name '" + spec.name +
             "' may hold only letters, digits, '_', '-' and '.'";
    }
  }
  if (!std::isfinite(spec.control_step_s) || spec.control_step_s <= 0 ||
      spec.control_step_s > 100) {
    return "control_step_s must be in (0, 100] s";
  }
  if (spec.max_episode_steps < 1) return "max_episode_steps must be >= 1";
  if (spec.action_dim < 1 || spec.action_dim > kMaxActionDim) {
    return "action_dim " + Int(spec.action_dim) + " is not in 1.." +
           Int(kMaxActionDim);
  }
  for (int i = 0; i < spec.action_dim; ++i) {
    const double lo = spec.action_min[static_cast<size_t>(i)];
    const double hi = spec.action_max[static_cast<size_t>(i)];
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) {
      return "action bounds of dimension " + Int(i) +
             " must be finite with action_min < action_max";
    }
  }
  if (spec.state_dim < 0 || spec.state_dim > kMaxStateDim) {
    return "state_dim " + Int(spec.state_dim) + " is not in 0.." +
           Int(kMaxStateDim);
  }
  if (spec.encoding != plant_spec_t::ENCODE_RAW &&
      spec.encoding != plant_spec_t::ALREADY_ENCODED) {
    return "encoding " + Int(spec.encoding) +
           " (0 = encode the raw observation, 1 = already encoded)";
  }
  if (spec.observation_dim < 1 || spec.observation_dim > kMaxObservationDim) {
    return "observation_dim " + Int(spec.observation_dim) + " is not in 1.." +
           Int(kMaxObservationDim);
  }
  if (spec.encoding == plant_spec_t::ALREADY_ENCODED) return "";
  int encoded = spec.observation_dim;
  for (int i = 0; i < spec.observation_dim; ++i) {
    const size_t d = static_cast<size_t>(i);
    if (!std::isfinite(spec.observation_min[d]) ||
        !std::isfinite(spec.observation_max[d]) ||
        !(spec.observation_min[d] < spec.observation_max[d])) {
      return "observation bounds of dimension " + Int(i) +
             " must be finite with observation_min < observation_max";
    }
    if (spec.sin_cos[d]) encoded++;
  }
  if (encoded > kMaxObservationDim) {
    return "the encoded observation would have " + Int(encoded) +
           " inputs (at most " + Int(kMaxObservationDim) + ")";
  }
  return "";
}

PlantSession::PlantSession(Options options) : options_(std::move(options)) {}

PlantSession::SpecVerdict PlantSession::OnSpec(const plant_spec_t& spec,
                                               int64_t now_us,
                                               std::string* why) {
  if (!options_.plant_name.empty() && spec.name != options_.plant_name) {
    return SpecVerdict::kIgnored;
  }
  if (spec.run_id != 0 && spec.run_id != options_.run_id) {
    return SpecVerdict::kIgnored;  // serves another run
  }
  if (joined_) {
    if (spec.name != spec_.name) return SpecVerdict::kIgnored;
    // Only the counter, the clock and the run binding may change.
    plant_spec_t same = spec;
    same.utime = spec_.utime;
    same.seq = spec_.seq;
    same.run_id = spec_.run_id;
    // Compared on the wire: every field, arrays included.
    std::vector<uint8_t> a(static_cast<size_t>(same.getEncodedSize()));
    std::vector<uint8_t> b(static_cast<size_t>(spec_.getEncodedSize()));
    same.encode(a.data(), 0, static_cast<int>(a.size()));
    spec_.encode(b.data(), 0, static_cast<int>(b.size()));
    if (a != b) {
      rejected_specs_++;
      last_spec_error_ =
          "plant " + spec.name + " changed its specification during the run";
      if (why) *why = last_spec_error_;
      return SpecVerdict::kRejected;
    }
    last_heard_us_ = now_us;
    return SpecVerdict::kHeartbeat;
  }
  const std::string error = CheckPlantSpec(spec);
  if (!error.empty()) {
    rejected_specs_++;
    last_spec_error_ = "plant '" + spec.name + "': " + error;
    if (why) *why = last_spec_error_;
    return SpecVerdict::kRejected;
  }
  spec_ = spec;
  joined_ = true;
  last_heard_us_ = now_us;
  return SpecVerdict::kJoined;
}

plant_command_t PlantSession::MakeCommand(int8_t kind, int64_t now_us) {
  plant_command_t c{};
  c.utime = 0;  // the publisher stamps its wall clock
  c.run_id = options_.run_id;
  c.seq = next_command_seq_++;
  c.plant = spec_.name;
  c.kind = kind;
  c.realtime = options_.realtime;
  c.tick_period_us = options_.realtime ? options_.tick_period_us : 0;
  c.test = false;
  c.seed = options_.seed;
  c.episode = episode_;
  c.state_seq = have_state_ ? state_.seq : -1;
  c.action_dim = static_cast<int32_t>(spec_.action_dim);
  c.action.assign(static_cast<size_t>(spec_.action_dim), 0.0);
  last_sent_us_ = now_us;
  return c;
}

void PlantSession::StartAwaiting(Awaited what, int64_t now_us) {
  awaiting_ = true;
  awaited_ = what;
  arrived_ = false;
  awaited_since_us_ = now_us;
  // Real time: the tick may already have come.
  while (!early_.empty() && !arrived_) {
    const auto [state, heard_us] = early_.front();
    early_.pop_front();
    std::string ignored;
    Take(state, heard_us, &ignored);
  }
}

plant_command_t PlantSession::Reset(bool test, int episode, int64_t now_us) {
  if (!joined_) throw std::logic_error("PlantSession::Reset before joining");
  episode_ = episode;
  command_ = MakeCommand(plant_command_t::RESET, now_us);
  command_.test = test;
  reset_seq_ = command_.seq;
  early_.clear();  // ticks of the previous episode
  StartAwaiting(Awaited::kStart, now_us);
  return command_;
}

plant_command_t PlantSession::Act(const Eigen::VectorXd& action,
                                  int64_t now_us) {
  if (!have_state_ || action.size() != spec_.action_dim) {
    throw std::logic_error("PlantSession::Act without a state or width");
  }
  command_ = MakeCommand(plant_command_t::ACT, now_us);
  for (int i = 0; i < spec_.action_dim; ++i) {
    command_.action[static_cast<size_t>(i)] = action[i];
  }
  commanded_ = action;
  StartAwaiting(Awaited::kNext, now_us);
  return command_;
}

void PlantSession::AwaitNextTick(int64_t now_us) {
  if (!options_.realtime || !have_state_) {
    throw std::logic_error("PlantSession::AwaitNextTick outside real time");
  }
  StartAwaiting(Awaited::kNext, now_us);
}

plant_command_t PlantSession::Stop(int64_t now_us) {
  awaiting_ = false;
  awaited_ = Awaited::kNone;
  plant_command_t c = MakeCommand(plant_command_t::STOP, now_us);
  command_ = c;
  return c;
}

PlantSession::Refusal PlantSession::Check(const plant_state_t& s) const {
  constexpr auto kWidth = &PlantStateCounters::wrong_width;
  constexpr auto kFinite = &PlantStateCounters::non_finite;
  constexpr auto kStale = &PlantStateCounters::stale;
  constexpr auto kMalformed = &PlantStateCounters::malformed;
  if (s.action_dim != spec_.action_dim ||
      s.observation_dim != spec_.observation_dim ||
      s.state_dim != spec_.state_dim) {
    return {kWidth, "widths action " + Int(s.action_dim) + ", observation " +
                        Int(s.observation_dim) + ", state " + Int(s.state_dim) +
                        " differ from the spec's (" + Int(spec_.action_dim) +
                        ", " + Int(spec_.observation_dim) + ", " +
                        Int(spec_.state_dim) + ")"};
  }
  if (!AllFinite(s.observation) || !AllFinite(s.state) ||
      !AllFinite(s.applied_action) || !std::isfinite(s.reward)) {
    return {kFinite,
            "NaN or infinity in its observation, state, action or reward"};
  }
  if (s.episode_step < 0 || (s.episode_step == 0) == s.has_transition ||
      (s.episode_step == 0 && (s.absorbing || s.timeout))) {
    return {kMalformed,
            "episode_step " + Int(s.episode_step) +
                (s.has_transition ? " with" : " without") +
                " a transition, or a start state that ends the episode"};
  }
  if (!awaiting_) {
    return {kStale, "no state was awaited"};
  }
  if (s.episode != episode_ || s.command_seq < reset_seq_) {
    return {kStale, "for episode " + Int(s.episode) + " / command " +
                        Int(s.command_seq) + ", awaited episode " +
                        Int(episode_) + " from reset " + Int(reset_seq_)};
  }
  if (s.command_seq > command_.seq) {
    return {kMalformed, "answers command " + Int(s.command_seq) +
                            ", which was never sent (last " +
                            Int(command_.seq) + ")"};
  }
  const int expected_step =
      awaited_ == Awaited::kStart ? 0 : state_.episode_step + 1;
  if (!options_.realtime) {
    if (s.command_seq != command_.seq || s.episode_step != expected_step) {
      return {kStale, "answers command " + Int(s.command_seq) +
                          " at episode_step " + Int(s.episode_step) +
                          ", awaited command " + Int(command_.seq) +
                          " at episode_step " + Int(expected_step)};
    }
    if (awaited_ == Awaited::kNext) {
      for (int i = 0; i < spec_.action_dim; ++i) {
        if (s.applied_action[static_cast<size_t>(i)] != commanded_[i]) {
          return {kMalformed, "applied action differs from the commanded one"};
        }
      }
    }
    return {};
  }
  // Real time: the start state answers the reset; then every tick is the
  // next step, whatever act it applied.
  if (awaited_ == Awaited::kStart) {
    if (s.command_seq != reset_seq_ || s.episode_step != 0) {
      return {kStale, "awaited the start state of reset " + Int(reset_seq_)};
    }
    return {};
  }
  if (s.episode_step < expected_step) {
    return {kStale, "episode_step " + Int(s.episode_step) +
                        " is older than the " + Int(expected_step) +
                        " awaited"};
  }
  return {};
}

PlantSession::StateVerdict PlantSession::Take(const plant_state_t& s,
                                              int64_t now_us,
                                              std::string* why) {
  const Refusal refusal = Check(s);
  if (refusal.counter != nullptr) {
    counters_.*refusal.counter += 1;
    last_state_error_ = "state " + Int(s.seq) + ": " + refusal.why;
    if (why) *why = last_state_error_;
    return StateVerdict::kRejected;
  }
  if (options_.realtime && awaited_ == Awaited::kNext) {
    counters_.lost += s.episode_step - (state_.episode_step + 1);
    if (s.action_held) counters_.held++;
  }
  state_ = s;
  have_state_ = true;
  state_heard_us_ = now_us;
  arrived_ = true;
  awaiting_ = false;
  awaited_ = Awaited::kNone;
  counters_.accepted++;
  return StateVerdict::kAccepted;
}

PlantSession::StateVerdict PlantSession::OnState(const plant_state_t& s,
                                                 int64_t now_us,
                                                 std::string* why) {
  if (!joined_ || s.plant != spec_.name) {
    counters_.malformed++;
    last_state_error_ = "state " + Int(s.seq) + " from plant '" + s.plant +
                        "', not the joined plant '" + spec_.name + "'";
    if (why) *why = last_state_error_;
    return StateVerdict::kRejected;
  }
  last_heard_us_ = now_us;
  const int64_t newest_seq = !early_.empty() ? early_.back().first.seq
                             : have_state_   ? state_.seq
                                             : -1;
  if (have_state_ && s.seq == state_.seq) {
    counters_.repeats++;
    return StateVerdict::kRepeat;
  }
  if (s.seq <= newest_seq) {
    counters_.out_of_order++;
    last_state_error_ = "state " + Int(s.seq) + " comes after state " +
                        Int(newest_seq) + ": out of order";
    if (why) *why = last_state_error_;
    return StateVerdict::kRejected;
  }
  if (options_.realtime && !awaiting_ && have_state_ && s.episode == episode_ &&
      s.command_seq >= reset_seq_ && s.episode_step > state_.episode_step) {
    // The next tick, before hbf-sim awaits it: kept for then.
    if (early_.size() == kMaxEarlyStates) {
      early_.pop_front();
      counters_.lost++;
    }
    early_.emplace_back(s, now_us);
    return StateVerdict::kQueued;
  }
  return Take(s, now_us, why);
}

PlantSession::Wait PlantSession::Poll(int64_t now_us) {
  if (arrived_) return Wait::kArrived;
  if (joined_ && now_us - last_heard_us_ > options_.timeout_us) {
    return Wait::kLost;
  }
  if (!awaiting_) return Wait::kWaiting;
  if (now_us - awaited_since_us_ > options_.timeout_us) return Wait::kLost;
  // Lockstep repeats what is unanswered; real time repeats only a reset
  // (a late act is of no use to a plant that has moved on).
  const bool may_resend = !options_.realtime || awaited_ == Awaited::kStart;
  if (may_resend && now_us - last_sent_us_ >= options_.resend_us) {
    last_sent_us_ = now_us;
    resent_++;
    return Wait::kResend;
  }
  return Wait::kWaiting;
}

std::string PlantSession::LostReason(int64_t now_us) const {
  const double silent_s = (now_us - last_heard_us_) * 1e-6;
  const double waited_s = (now_us - awaited_since_us_) * 1e-6;
  char text[256];
  if (now_us - last_heard_us_ > options_.timeout_us) {
    std::snprintf(text, sizeof(text),
                  "plant %s lost: nothing heard from it for %.3f s "
                  "(plant.timeout_s)",
                  spec_.name.c_str(), silent_s);
  } else {
    std::snprintf(text, sizeof(text),
                  "plant %s lost: alive, but no usable answer to command "
                  "%lld in %.3f s (plant.timeout_s)%s%s",
                  spec_.name.c_str(), static_cast<long long>(command_.seq),
                  waited_s, last_state_error_.empty() ? "" : "; last refused ",
                  last_state_error_.c_str());
  }
  return text;
}

void PlantSession::Paused(int64_t gap_us) {
  last_heard_us_ += gap_us;
  awaited_since_us_ += gap_us;
  last_sent_us_ += gap_us;
}

}  // namespace hbf
