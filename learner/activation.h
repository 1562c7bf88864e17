#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace hbf {

/// Hidden and output activations of a dense layer. kSoftmax normalises over
/// the layer's units, separately for every sample (column) of a batch.
enum class Activation { kRelu, kSoftmax, kTanh, kSigmoid, kElu, kLinear };

/// Parses "relu", "softmax", "tanh", "sigmoid", "elu" or "linear". Throws
/// std::invalid_argument naming the accepted values otherwise.
Activation ParseActivation(const std::string& name);

/// The name ParseActivation accepts for `activation`.
std::string ActivationName(Activation activation);

/// The names ParseActivation accepts, in documentation order.
const std::vector<std::string>& ActivationNames();

/// Replaces the pre-activations `z` (units x batch) by the activations.
void ApplyActivation(Activation activation, Eigen::Ref<Eigen::MatrixXf> z);

/// Given the activations `y` and, in `grad`, dL/dy, overwrites `grad` with
/// dL/dz. Every derivative is expressed through y, so z need not be kept.
void ActivationBackward(Activation activation,
                        const Eigen::Ref<const Eigen::MatrixXf>& y,
                        Eigen::Ref<Eigen::MatrixXf> grad);

}  // namespace hbf
