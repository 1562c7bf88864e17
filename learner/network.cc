#include "learner/network.h"

#include "common/check.h"

namespace hbf {

Network::Network(int inputs, const std::vector<int>& units,
                 const std::vector<Activation>& activations, int side_layer,
                 int side_inputs)
    : inputs_(inputs), side_layer_(side_layer), side_inputs_(side_inputs) {
  HBF_CHECK(!units.empty() && units.size() == activations.size());
  HBF_CHECK(side_layer < static_cast<int>(units.size()));
  HBF_CHECK((side_layer > 0) == (side_inputs > 0));
  int offset = 0;
  int in = inputs;
  for (size_t i = 0; i < units.size(); ++i) {
    if (static_cast<int>(i) == side_layer) in += side_inputs;
    layers_.emplace_back(in, units[i], activations[i], offset);
    offset += layers_.back().parameter_count();
    in = units[i];
  }
  params_ = Eigen::VectorXf::Zero(offset);
  grads_ = Eigen::VectorXf::Zero(offset);
}

void Network::InitGlorot(Rng* rng) {
  for (const auto& layer : layers_) layer.InitGlorot(&params_, rng);
}

Network::Workspace Network::MakeWorkspace(int batch) const {
  HBF_CHECK(batch > 0);
  Workspace ws;
  ws.batch = batch;
  for (const auto& layer : layers_) {
    ws.x.push_back(Eigen::MatrixXf::Zero(layer.inputs(), batch));
  }
  ws.x.push_back(Eigen::MatrixXf::Zero(outputs(), batch));
  ws.g = ws.x;
  return ws;
}

Eigen::Block<Eigen::MatrixXf> Network::SideInput(Workspace* ws) const {
  HBF_CHECK(side_layer_ > 0);
  return ws->x[side_layer_].bottomRows(side_inputs_);
}

Eigen::Block<Eigen::MatrixXf> Network::SideInputGrad(Workspace* ws) const {
  HBF_CHECK(side_layer_ > 0);
  return ws->g[side_layer_].bottomRows(side_inputs_);
}

void Network::Forward(const Eigen::VectorXf& params, Workspace* ws) const {
  for (size_t i = 0; i < layers_.size(); ++i) {
    const DenseLayer& layer = layers_[i];
    // The output goes straight into the top rows of the next input, which
    // leaves room below for the side input.
    layer.Forward(params, ws->x[i], ws->x[i + 1].topRows(layer.units()));
  }
}

void Network::BackwardParameters(Workspace* ws) {
  for (int i = num_layers() - 1; i >= 0; --i) {
    const DenseLayer& layer = layers_[i];
    auto dz = ws->g[i + 1].topRows(layer.units());
    layer.ActivationBackward(ws->x[i + 1].topRows(layer.units()), dz);
    layer.ParameterGradients(ws->x[i], dz, &grads_);
    if (i > 0) {
      // Only the rows fed by the previous layer; the side input needs none.
      const int rows = layers_[i - 1].units();
      layer.InputGradients(params_, dz, 0, rows, ws->g[i].topRows(rows));
    }
  }
}

void Network::BackwardSideInput(Workspace* ws) const {
  HBF_CHECK(side_layer_ > 0);
  for (int i = num_layers() - 1; i >= side_layer_; --i) {
    const DenseLayer& layer = layers_[i];
    auto dz = ws->g[i + 1].topRows(layer.units());
    layer.ActivationBackward(ws->x[i + 1].topRows(layer.units()), dz);
    if (i > side_layer_) {
      const int rows = layers_[i - 1].units();
      layer.InputGradients(params_, dz, 0, rows, ws->g[i].topRows(rows));
    } else {
      layer.InputGradients(params_, dz, layer.inputs() - side_inputs_,
                           side_inputs_, ws->g[i].bottomRows(side_inputs_));
    }
  }
}

}  // namespace hbf
