#pragma once

#include <string>

#include <Eigen/Core>

namespace hbf {

/// Checks a state given from outside (ResetToState): width `dim`, all
/// entries finite. Throws std::invalid_argument naming `env_name`.
void CheckStateInput(const std::string& env_name,
                     const Eigen::Ref<const Eigen::VectorXd>& state, int dim);

/// Throws std::logic_error unless an episode is in progress: Step before
/// the first Reset or after the episode ended is a caller bug.
void CheckEpisodeInProgress(const std::string& env_name, bool started,
                            bool done);

}  // namespace hbf
