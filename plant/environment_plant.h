#pragma once

#include <memory>
#include <string>

#include "plant/plant.h"
#include "sim/environment.h"

namespace hbf {

/// A built-in environment as a plant (what hbf-plant serves): the same
/// dynamics, starts and rewards as inside hbf-sim, with already encoded
/// observations, so that a run gives the networks the same bits either
/// way.
class EnvironmentPlant final : public Plant {
 public:
  /// `name` is the plant name announced ("" = the environment's).
  EnvironmentPlant(std::unique_ptr<Environment> env, std::string name);

  PlantDescription Describe() const override;
  void Seed(int64_t seed) override;
  PlantOutput Reset(bool test) override;
  PlantOutput Step(const Eigen::VectorXd& action) override;

 private:
  PlantOutput Output(const StepResult& result) const;

  std::unique_ptr<Environment> env_;
  std::string name_;
};

}  // namespace hbf
