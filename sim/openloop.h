#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/lcm_url.h"
#include "sim/env_factory.h"
#include "sim/environment.h"

namespace hbf {

/// What hbf-openloop was asked to do.
struct OpenLoopArgs {
  std::string env;           // environment name, or "external" (a plant)
  uint64_t seed = 0;         // start-state seed
  std::string actions_path;  // CSV of actions, one row per step
  bool test = false;         // use the test start distribution
  EnvOptions env_options;    // grl_compat, half-cheetah model override
  std::string output_path;   // empty = standard output
  // --env external: a plant process driven over the plant protocol, in
  // lockstep (plant/external_plant.h).
  std::string plant_name;                // "" = the first plant that joins
  std::string lcm_url = kDefaultLcmUrl;  // the plant's LCM URL
  std::string key_file;                  // run key ("" = none)
  bool insecure = false;                 // ttl=1 without a key
  double join_timeout_s = 10;            // wait for the plant's spec, s
};

/// The name of --env that drives a plant process instead of a built-in
/// environment.
inline constexpr const char* kExternalEnv = "external";

/// Parses hbf-openloop's command line (--env NAME --seed N --actions FILE
/// [--test] [--grl-compat] [--output FILE] [--model FILE] [--help]; with
/// --env external also [--plant NAME] [--lcm-url URL] [--key-file FILE]
/// [--insecure] [--join-timeout-s S], which no built-in environment takes).
/// Returns nullopt after printing the usage to `help_out` for --help.
/// Throws std::invalid_argument for unknown, missing, malformed or
/// misplaced options.
std::optional<OpenLoopArgs> ParseOpenLoopArgs(int argc, const char* const* argv,
                                              std::ostream& help_out);

/// Reads an action CSV: one row per step with `action_dim` comma-separated
/// finite numbers; lines starting with '#' are comments and blank lines are
/// skipped; nothing else may appear. `source` names the input in messages.
/// Throws std::invalid_argument "SOURCE:LINE: problem" for a wrong width, a
/// field that is not a number, NaN or infinity, and for a file without any
/// action row.
std::vector<Eigen::VectorXd> ParseActionCsv(std::istream& in,
                                            const std::string& source,
                                            int action_dim);

/// ParseActionCsv on the file at `path`; also throws std::invalid_argument
/// when the file cannot be opened.
std::vector<Eigen::VectorXd> ReadActionFile(const std::string& path,
                                            int action_dim);

/// What RunOpenLoop did.
struct OpenLoopSummary {
  int steps = 0;               // control steps taken
  double total_return = 0;     // sum of the rewards
  bool episode_ended = false;  // by a timeout or an absorbing failure
  int unused_actions = 0;      // rows left when the episode ended
};

/// `action` clipped to the declared bounds of `spec`, dimension by
/// dimension (what a plant process is sent: it refuses actions outside its
/// bounds). Throws std::invalid_argument for a wrong width or a non-finite
/// entry, as AppliedAction() does.
Eigen::VectorXd ClipToBounds(const EnvSpec& spec,
                             const Eigen::Ref<const Eigen::VectorXd>& action);

/// Seeds `env`, resets it (test or learning start) and applies `actions` in
/// order until they run out or the episode ends. Writes a CSV to `csv`: a
/// header line, then row 0 with the start (empty action and reward), then
/// one row per step with the state, observation and encoded observation
/// after the step, the action applied (after clipping), the reward and the
/// absorbing / timeout flags (0 or 1). Doubles are printed with %.17g, so
/// they round-trip exactly. With `clip_to_bounds` every action is clipped
/// to the spec's bounds before it is applied (ClipToBounds: for a plant
/// process); otherwise the environment applies it by its own rule
/// (AppliedAction: the pendulum and the half cheetah clip, the cart poles
/// do not).
OpenLoopSummary RunOpenLoop(Environment& env, uint64_t seed, bool test,
                            const std::vector<Eigen::VectorXd>& actions,
                            std::ostream& csv, bool clip_to_bounds = false);

/// The whole hbf-openloop program. Returns the exit code: 0 on success, 1
/// when the plant process (--env external) did not join in time, was lost
/// or LCM could not start, 2 for bad arguments or input files, 3 when a
/// signal stopped the wait for a plant (the message goes to `err`).
int OpenLoopMain(int argc, const char* const* argv, std::ostream& out,
                 std::ostream& err);

}  // namespace hbf
