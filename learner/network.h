#pragma once

#include <vector>

#include <Eigen/Core>

#include "common/random.h"
#include "learner/dense_layer.h"

namespace hbf {

/// A chain of dense layers with all parameters in one flat float vector.
/// Optionally one layer (`side_layer` > 0) takes a side input concatenated
/// below the previous layer's output: the critic's action, which enters at
/// its second layer.
class Network {
 public:
  /// Buffers for one batch size, allocated once. x[i] is the input of layer
  /// i (x[0] the network input, x[L] its output); for the side layer the
  /// bottom rows of its input hold the side input. g[i] holds dL/dx[i].
  struct Workspace {
    int batch = 0;
    std::vector<Eigen::MatrixXf> x;
    std::vector<Eigen::MatrixXf> g;
  };

  Network(int inputs, const std::vector<int>& units,
          const std::vector<Activation>& activations, int side_layer = -1,
          int side_inputs = 0);

  int inputs() const { return inputs_; }
  int outputs() const { return layers_.back().units(); }
  int side_layer() const { return side_layer_; }
  int side_inputs() const { return side_inputs_; }
  int num_layers() const { return static_cast<int>(layers_.size()); }
  const DenseLayer& layer(int i) const { return layers_[i]; }
  int parameter_count() const { return static_cast<int>(params_.size()); }

  Eigen::VectorXf& params() { return params_; }
  const Eigen::VectorXf& params() const { return params_; }
  Eigen::VectorXf& grads() { return grads_; }
  const Eigen::VectorXf& grads() const { return grads_; }

  /// Glorot-uniform weights and zero biases, layer by layer.
  void InitGlorot(Rng* rng);

  /// Allocates the buffers for batches of `batch` samples.
  Workspace MakeWorkspace(int batch) const;

  /// Where the caller puts the network input and the side input, and reads
  /// the output.
  Eigen::MatrixXf& Input(Workspace* ws) const { return ws->x[0]; }
  Eigen::Block<Eigen::MatrixXf> SideInput(Workspace* ws) const;
  const Eigen::MatrixXf& Output(const Workspace& ws) const {
    return ws.x.back();
  }
  /// dL/d(output), set by the caller before a backward pass.
  Eigen::MatrixXf& OutputGrad(Workspace* ws) const { return ws->g.back(); }
  /// dL/d(side input), valid after BackwardSideInput.
  Eigen::Block<Eigen::MatrixXf> SideInputGrad(Workspace* ws) const;

  /// Forward pass with the parameters `params` (the online ones or a
  /// target copy with the same layout).
  void Forward(const Eigen::VectorXf& params, Workspace* ws) const;
  void Forward(Workspace* ws) const { Forward(params_, ws); }

  /// Backward pass from OutputGrad after a Forward with params(): writes
  /// every parameter gradient into grads() and the input gradients needed
  /// for them (none for the network input or the side input). Overwrites
  /// the g buffers.
  void BackwardParameters(Workspace* ws);

  /// Backward pass from OutputGrad to the side input only (no parameter
  /// gradients): the critic's dQ/da. Overwrites the g buffers.
  void BackwardSideInput(Workspace* ws) const;

 private:
  int inputs_;
  int side_layer_;
  int side_inputs_;
  std::vector<DenseLayer> layers_;
  Eigen::VectorXf params_;
  Eigen::VectorXf grads_;
};

}  // namespace hbf
