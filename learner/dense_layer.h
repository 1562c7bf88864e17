#pragma once

#include <Eigen/Core>

#include "common/random.h"
#include "learner/activation.h"

namespace hbf {

/// One fully connected layer y = f(W x + b) over a batch held as columns
/// (x: inputs x batch, y: units x batch). The layer owns no numbers: its
/// weights (units x inputs, column-major) and then its biases (units) live at
/// `offset` in a flat parameter vector shared by the whole network, so that
/// Adam, the soft target update and checkpoints each run over one vector.
/// Gradients use the same layout in a second vector.
class DenseLayer {
 public:
  DenseLayer(int inputs, int units, Activation activation, int offset);

  int inputs() const { return inputs_; }
  int units() const { return units_; }
  Activation activation() const { return activation_; }
  int offset() const { return offset_; }
  /// Number of floats: units * inputs weights plus units biases.
  int parameter_count() const { return units_ * (inputs_ + 1); }

  Eigen::Map<const Eigen::MatrixXf> Weights(const Eigen::VectorXf& p) const {
    return Eigen::Map<const Eigen::MatrixXf>(p.data() + offset_, units_,
                                             inputs_);
  }
  Eigen::Map<Eigen::MatrixXf> Weights(Eigen::VectorXf* p) const {
    return Eigen::Map<Eigen::MatrixXf>(p->data() + offset_, units_, inputs_);
  }
  Eigen::Map<const Eigen::VectorXf> Biases(const Eigen::VectorXf& p) const {
    return Eigen::Map<const Eigen::VectorXf>(
        p.data() + offset_ + units_ * inputs_, units_);
  }
  Eigen::Map<Eigen::VectorXf> Biases(Eigen::VectorXf* p) const {
    return Eigen::Map<Eigen::VectorXf>(p->data() + offset_ + units_ * inputs_,
                                       units_);
  }

  /// Keras' default initialisation: weights uniform in +-sqrt(6 / (inputs +
  /// units)) (Glorot), drawn column by column, and zero biases.
  void InitGlorot(Eigen::VectorXf* params, Rng* rng) const;

  /// y = f(W x + b) with the parameters in `params`.
  void Forward(const Eigen::VectorXf& params,
               const Eigen::Ref<const Eigen::MatrixXf>& x,
               Eigen::Ref<Eigen::MatrixXf> y) const;

  /// Turns dL/dy (in `grad`) into dL/dz in place, given the outputs y.
  void ActivationBackward(const Eigen::Ref<const Eigen::MatrixXf>& y,
                          Eigen::Ref<Eigen::MatrixXf> grad) const {
    hbf::ActivationBackward(activation_, y, grad);
  }

  /// Writes dL/dW = dz x^T and dL/db = sum over the batch of dz into `grads`
  /// (overwriting), from the layer input x and dL/dz.
  void ParameterGradients(const Eigen::Ref<const Eigen::MatrixXf>& x,
                          const Eigen::Ref<const Eigen::MatrixXf>& dz,
                          Eigen::VectorXf* grads) const;

  /// dL/dx for the `count` inputs starting at `first`: W[:,
  /// first:first+count]^T dz, written into `dx` (count x batch). Computing only
  /// the rows that are needed saves work (the actor step needs dQ/da only).
  void InputGradients(const Eigen::VectorXf& params,
                      const Eigen::Ref<const Eigen::MatrixXf>& dz, int first,
                      int count, Eigen::Ref<Eigen::MatrixXf> dx) const;

 private:
  int inputs_;
  int units_;
  Activation activation_;
  int offset_;
};

}  // namespace hbf
