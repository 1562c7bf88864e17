#pragma once

#include <cstdio>
#include <string>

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
inline constexpr const char* kProposalChannelPattern = "HBF_PROPOSAL_.*";
inline constexpr const char* kLearnerStatusChannelPattern =
    "HBF_LEARNER_STATUS_.*";

/// Largest ensemble and action width the protocol accepts.
inline constexpr int kMaxMembers = 64;
inline constexpr int kMaxActionDim = 64;
inline constexpr int kMaxObservationDim = 256;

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
