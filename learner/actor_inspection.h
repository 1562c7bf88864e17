#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "learner/actor_saturation.h"
#include "learner/ddpg_config.h"

namespace hbf {

/// What hbf-inspect-actor looks at and how.
struct ActorInspectionOptions {
  std::string run_dir;  // an ensemble run folder or a single's results folder
  int episodes = 30;    // probe episodes (the first one a test episode)
  uint64_t seed = 1;    // start states of the probe episodes
};

/// One learner's actor, measured.
struct InspectedActor {
  int member = 0;          // member id (0 for a single)
  std::string checkpoint;  // the file it was loaded from
  DdpgConfig ddpg;         // its hyperparameters
  ActorSaturation saturation;
};

/// Loads every learner of `options.run_dir` and measures its actor
/// (MeasureActorSaturation) at the states of `options.episodes` probe
/// episodes of the run's environment: the first from the test start, driven
/// by the actor itself without noise (what a test episode sees), the others
/// from the learning start distribution, driven by a fixed swept action
/// that reaches both bounds, so that states off the actor's own path count
/// too. Each actor is measured at its own test episode and the shared probe
/// episodes.
///
/// The folder is either an ensemble run folder (config.ini as hbf-sim
/// writes it, checkpoints/member_NN.ckpt) or a results folder of
/// hbf-train-single (config.ini with [run] checkpoint_in, checkpoint.bin).
/// Throws std::invalid_argument naming the file for a folder that is neither, a
/// config that does not parse, a missing member checkpoint, or one that
/// does not load (LoadCheckpoint's checks).
std::vector<InspectedActor> InspectActors(
    const ActorInspectionOptions& options);

/// One line per actor: its shape, the pre-activation range, the pinned
/// share of its outputs (states x action dimensions), and "FROZEN" when
/// every output is pinned.
std::string FormatInspection(const std::vector<InspectedActor>& actors);

}  // namespace hbf
