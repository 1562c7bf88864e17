#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace hbf {

// LCM channel names of the protocol (docs/protocol.md). Per-member channels
// carry the member id in two digits so lcm-spy shows each member's rate.
inline constexpr const char* kRunChannel = "HBF_RUN";
inline constexpr const char* kReadyChannel = "HBF_READY";
inline constexpr const char* kStepChannel = "HBF_STEP";
inline constexpr const char* kActionChannel = "HBF_ACTION";
inline constexpr const char* kEpisodeChannel = "HBF_EPISODE";
inline constexpr const char* kRunEndChannel = "HBF_RUN_END";
inline constexpr const char* kArbiterStatusChannel = "HBF_ARBITER_STATUS";
inline constexpr const char* kCheckpointChannel = "HBF_CHECKPOINT";
// Whole-run checkpoints (docs/resume.md): hbf-sim asks, the others answer.
inline constexpr const char* kRunCheckpointChannel = "HBF_RUN_CHECKPOINT";
inline constexpr const char* kCheckpointDoneChannel = "HBF_CHECKPOINT_DONE";
// The plant protocol (docs/plants.md): an environment as a process.
inline constexpr const char* kPlantSpecChannel = "HBF_PLANT_SPEC";
inline constexpr const char* kPlantCommandChannel = "HBF_PLANT_COMMAND";
inline constexpr const char* kPlantStateChannel = "HBF_PLANT_STATE";
inline constexpr const char* kProposalChannelPattern = "HBF_PROPOSAL_.*";
inline constexpr const char* kLearnerStatusChannelPattern =
    "HBF_LEARNER_STATUS_.*";

/// Largest ensemble and action width the protocol accepts.
inline constexpr int kMaxMembers = 64;
inline constexpr int kMaxActionDim = 64;
inline constexpr int kMaxObservationDim = 256;
/// Largest raw environment state width a step may carry.
inline constexpr int kMaxStateDim = 256;

/// The largest value the protocol accepts in the length field
/// `length_field` of any message type (the arrays it sizes are bounded by
/// it before anything is decoded, common/wire_check.h); 0 for a name that
/// sizes no array. Every array of lcmtypes/*.lcm must be sized by a field
/// named here: the generated hbf/wire_rules.hpp does not compile otherwise.
constexpr int64_t MaxArrayLength(std::string_view length_field) {
  if (length_field == "observation_dim") return kMaxObservationDim;
  if (length_field == "state_dim") return kMaxStateDim;
  if (length_field == "action_dim") return kMaxActionDim;
  if (length_field == "num_members") return kMaxMembers;
  if (length_field == "num_active") return kMaxMembers;
  return 0;
}

inline std::string ProposalChannel(int member) {
  char name[32];
  std::snprintf(name, sizeof(name), "HBF_PROPOSAL_%02d", member);
  return name;
}

inline std::string LearnerStatusChannel(int member) {
  char name[40];
  std::snprintf(name, sizeof(name), "HBF_LEARNER_STATUS_%02d", member);
  return name;
}

}  // namespace hbf
