#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/random.h"

namespace hbf {

/// Dimensions and bounds of an environment, fixed at construction.
struct EnvSpec {
  std::string name;   // pendulum, cart_pole, cart_double_pole, half_cheetah
  int state_dim = 0;  // raw state width (without the time variable)
  int observation_dim = 0;  // raw observation width
  int encoded_dim = 0;      // width of the encoded observation the networks see
  int action_dim = 0;       // action width
  Eigen::VectorXd action_min;  // per-dimension action bounds, action units
  Eigen::VectorXd action_max;
  Eigen::VectorXd observation_min;  // declared raw observation bounds used
  Eigen::VectorXd observation_max;  // by the encoding (normalisation)
  int max_episode_steps = 0;        // time limit in control steps
  double control_step_s = 0;        // simulated seconds per control step
};

/// What one control step returned.
struct StepResult {
  double reward = 0;       // unscaled reward of the transition
  bool absorbing = false;  // failure: terminal and absorbing (no bootstrap)
  bool timeout = false;    // time limit reached: terminal, not absorbing
  // The action the plant executed, where it reports one that may differ
  // from the one given (a real-time plant that held its previous action);
  // empty = the one given.
  Eigen::VectorXd applied_action;
};

/// One environment: the dynamics, the task (reward, termination, start
/// distribution) and the observation encoding. Every environment owns its
/// random generator, seeded with Seed(); equal seeds and equal actions give
/// bit-identical trajectories.
class Environment {
 public:
  virtual ~Environment() = default;

  virtual const EnvSpec& Spec() const = 0;

  /// Seeds the start-state distribution.
  virtual void Seed(uint64_t seed) = 0;

  /// The generator of the start states, which a whole-run checkpoint saves
  /// between two episodes (docs/resume.md); null where the start states are
  /// drawn elsewhere (a plant process draws its own).
  virtual Rng* start_state_rng() { return nullptr; }

  /// Starts an episode. Test episodes use the test start distribution.
  virtual void Reset(bool test_episode) = 0;

  /// Applies `action` (width action_dim, action units; clipped as the
  /// environment defines) for one control step.
  virtual StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& action) = 0;

  /// The raw state (width state_dim), SI units.
  virtual Eigen::VectorXd State() const = 0;

  /// The raw observation (width observation_dim).
  virtual Eigen::VectorXd Observation() const = 0;

  /// The encoded observation the networks see (width encoded_dim):
  /// normalised to [0, 1] by the declared bounds, with sin/cos of angles.
  virtual Eigen::VectorXd EncodedObservation() const = 0;

  /// Control steps taken in the current episode.
  virtual int EpisodeStep() const = 0;
};

/// An environment whose start states come from its own generator, seeded
/// with Seed(): the built-in ones.
class SeededEnvironment : public Environment {
 public:
  void Seed(uint64_t seed) override { rng_.Seed(seed); }
  Rng* start_state_rng() override { return &rng_; }

 protected:
  Rng rng_;
};

}  // namespace hbf
