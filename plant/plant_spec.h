#pragma once

#include <optional>
#include <string>
#include <vector>

#include "hbf/plant_spec_t.hpp"
#include "plant/plant.h"
#include "sim/environment.h"
#include "sim/observation_encoding.h"

namespace hbf {

/// A vector as a message's double array, and back.
std::vector<double> ToWire(const Eigen::VectorXd& v);
Eigen::VectorXd FromWire(const std::vector<double>& v);

/// The spec message of a plant's description (sizes the arrays; checks
/// nothing: CheckPlantSpec() does).
plant_spec_t ToPlantSpec(const PlantDescription& plant);

/// The environment spec hbf-sim runs with for a joined plant (a spec that
/// passed CheckPlantSpec): encoded_dim is what the networks see.
EnvSpec PlantEnvSpec(const plant_spec_t& spec);

/// The encoding hbf-sim applies to the plant's raw observations; nullopt
/// for a plant whose observations are already encoded.
std::optional<ObservationEncoding> PlantObservationEncoding(
    const plant_spec_t& spec);

}  // namespace hbf
