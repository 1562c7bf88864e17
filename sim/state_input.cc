#include "sim/state_input.h"

#include <stdexcept>

namespace hbf {

void CheckStateInput(const std::string& env_name,
                     const Eigen::Ref<const Eigen::VectorXd>& state, int dim) {
  if (state.size() != dim) {
    throw std::invalid_argument(env_name + ": state has " +
                                std::to_string(state.size()) +
                                " entries, expected " + std::to_string(dim));
  }
  if (!state.allFinite()) {
    throw std::invalid_argument(env_name + ": state is not finite");
  }
}

void CheckEpisodeInProgress(const std::string& env_name, bool started,
                            bool done) {
  if (!started) {
    throw std::logic_error(env_name + ": Step before Reset");
  }
  if (done) {
    throw std::logic_error(env_name +
                           ": Step after the episode ended (call Reset)");
  }
}

}  // namespace hbf
