#include "learner/ddpg.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "common/random.h"

namespace hbf {
namespace {

void FillBatch(Minibatch* b, Rng* rng) {
  auto fill = [rng](auto& m, double lo, double hi) {
    for (Eigen::Index i = 0; i < m.size(); ++i) {
      m(i) = static_cast<float>(rng->Uniform(lo, hi));
    }
  };
  fill(b->obs, -1, 1);
  fill(b->action, -1, 1);
  fill(b->reward, -2, 1);
  fill(b->next_obs, -1, 1);
  for (int j = 0; j < b->size(); ++j) b->continuation[j] = (j % 3 == 1) ? 0 : 1;
}

DdpgConfig SmallConfig(Activation activation) {
  DdpgConfig c;
  c.layer1 = 8;
  c.layer2 = 6;
  c.batch_size = 5;
  c.activation = activation;
  c.reward_scale = 0.5;
  c.gamma = 0.9;
  return c;
}

class DdpgGradientTest : public ::testing::TestWithParam<Activation> {};

// Both DDPG losses against central finite differences, for every
// parameter of the network that the loss trains.
TEST_P(DdpgGradientTest, LossesMatchFiniteDifferences) {
  Ddpg ddpg(SmallConfig(GetParam()), /*obs_dim=*/3, /*action_dim=*/2, 7);
  Rng rng(3);
  FillBatch(&ddpg.batch(), &rng);
  // Make the targets differ from the online nets.
  for (int i = 0; i < ddpg.critic_target().size(); ++i) {
    ddpg.critic_target()[i] += float(rng.Uniform(-0.1, 0.1));
  }
  ddpg.ComputeTargets();
  ddpg.CriticLoss(/*gradients=*/true);
  const Eigen::VectorXf critic_grads = ddpg.critic().grads();
  const float h = 1e-3f;
  Eigen::VectorXf& cp = ddpg.critic().params();
  for (int k = 0; k < cp.size(); ++k) {
    const float saved = cp[k];
    cp[k] = saved + h;
    const double up = ddpg.CriticLoss(false);
    cp[k] = saved - h;
    const double down = ddpg.CriticLoss(false);
    cp[k] = saved;
    const double fd = (up - down) / (2.0 * h);
    EXPECT_NEAR(critic_grads[k], fd, 3e-3 + 3e-3 * std::abs(fd))
        << "critic param " << k;
  }
  ddpg.ActorLoss(/*gradients=*/true);
  const Eigen::VectorXf actor_grads = ddpg.actor().grads();
  // The actor step leaves the critic's gradients alone.
  EXPECT_EQ(ddpg.critic().grads(), critic_grads);
  Eigen::VectorXf& ap = ddpg.actor().params();
  for (int k = 0; k < ap.size(); ++k) {
    const float saved = ap[k];
    ap[k] = saved + h;
    const double up = ddpg.ActorLoss(false);
    ap[k] = saved - h;
    const double down = ddpg.ActorLoss(false);
    ap[k] = saved;
    const double fd = (up - down) / (2.0 * h);
    EXPECT_NEAR(actor_grads[k], fd, 3e-3 + 3e-3 * std::abs(fd))
        << "actor param " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Activations, DdpgGradientTest,
    ::testing::Values(Activation::kRelu, Activation::kSoftmax,
                      Activation::kTanh, Activation::kSigmoid,
                      Activation::kElu),
    [](const ::testing::TestParamInfo<Activation>& param_info) {
      return ActivationName(param_info.param);
    });

// ---------------------------------------------------------------------------
// An independent reference of one DDPG update, written out in double with
// explicit per-layer matrices (no code shared with the learner).

using Md = Eigen::MatrixXd;
using Vd = Eigen::VectorXd;

struct RefLayer {
  Md w;
  Vd b;
};

struct RefNet {
  std::vector<RefLayer> layers;
};

RefNet Unpack(const Eigen::VectorXf& p, const std::vector<int>& in,
              const std::vector<int>& out) {
  RefNet net;
  int offset = 0;
  for (size_t l = 0; l < in.size(); ++l) {
    RefLayer layer{Md(out[l], in[l]), Vd(out[l])};
    for (int j = 0; j < in[l]; ++j) {
      for (int i = 0; i < out[l]; ++i) layer.w(i, j) = p[offset++];
    }
    for (int i = 0; i < out[l]; ++i) layer.b[i] = p[offset++];
    net.layers.push_back(layer);
  }
  return net;
}

Vd Pack(const RefNet& net) {
  std::vector<double> v;
  for (const auto& l : net.layers) {
    for (int j = 0; j < l.w.cols(); ++j) {
      for (int i = 0; i < l.w.rows(); ++i) v.push_back(l.w(i, j));
    }
    for (int i = 0; i < l.b.size(); ++i) v.push_back(l.b[i]);
  }
  return Eigen::Map<Vd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

double Relu(double z) { return z > 0 ? z : 0; }

struct RefDdpg {
  int obs = 2, l1 = 3, l2 = 2, act = 1;
  double gamma = 0.9, rs = 0.5, tau = 0.5, actor_lr = 0.01, critic_lr = 0.02;
  RefNet actor, critic, actor_t, critic_t;
  Vd am, av, cm, cv;
  int t = 0;

  // Actor forward for one observation; keeps the hidden activations.
  Vd Actor(const RefNet& n, const Vd& s, Vd* h1, Vd* h2) const {
    *h1 = (n.layers[0].w * s + n.layers[0].b).unaryExpr(&Relu);
    *h2 = (n.layers[1].w * *h1 + n.layers[1].b).unaryExpr(&Relu);
    return (n.layers[2].w * *h2 + n.layers[2].b).array().tanh();
  }
  double Critic(const RefNet& n, const Vd& s, const Vd& a, Vd* g1, Vd* x2,
                Vd* g2) const {
    *g1 = (n.layers[0].w * s + n.layers[0].b).unaryExpr(&Relu);
    *x2 = Vd(l1 + act);
    *x2 << *g1, a;
    *g2 = (n.layers[1].w * *x2 + n.layers[1].b).unaryExpr(&Relu);
    return (n.layers[2].w * *g2 + n.layers[2].b)(0);
  }

  static void AdamStep(Vd* p, const Vd& g, Vd* m, Vd* v, double lr, int t) {
    const double lr_t =
        lr * std::sqrt(1 - std::pow(0.999, t)) / (1 - std::pow(0.9, t));
    for (int i = 0; i < p->size(); ++i) {
      (*m)[i] = 0.9 * (*m)[i] + 0.1 * g[i];
      (*v)[i] = 0.999 * (*v)[i] + 0.001 * g[i] * g[i];
      (*p)[i] -= lr_t * (*m)[i] / (std::sqrt((*v)[i]) + 1e-8);
    }
  }

  // One update; returns the critic and actor gradients.
  std::pair<Vd, Vd> Update(const Md& s, const Md& a, const Vd& r, const Md& s2,
                           const Vd& cont) {
    const int batch = static_cast<int>(s.cols());
    ++t;
    Vd h1, h2, g1, x2, g2;
    // Critic gradient of mean (Q - y)^2.
    RefNet dc = critic;
    for (auto& l : dc.layers) {
      l.w.setZero();
      l.b.setZero();
    }
    for (int j = 0; j < batch; ++j) {
      const Vd a2 = Actor(actor_t, s2.col(j), &h1, &h2);
      const double y =
          rs * r[j] +
          cont[j] * gamma * Critic(critic_t, s2.col(j), a2, &g1, &x2, &g2);
      const double q = Critic(critic, s.col(j), a.col(j), &g1, &x2, &g2);
      const double dq = 2 * (q - y) / batch;
      dc.layers[2].w += dq * g2.transpose();
      dc.layers[2].b[0] += dq;
      Vd dz2 = critic.layers[2].w.transpose() * dq;
      for (int i = 0; i < l2; ++i) dz2[i] *= g2[i] > 0 ? 1 : 0;
      dc.layers[1].w += dz2 * x2.transpose();
      dc.layers[1].b += dz2;
      Vd dz1 = (critic.layers[1].w.transpose() * dz2).head(l1);
      for (int i = 0; i < l1; ++i) dz1[i] *= g1[i] > 0 ? 1 : 0;
      dc.layers[0].w += dz1 * s.col(j).transpose();
      dc.layers[0].b += dz1;
    }
    Vd cp = Pack(critic);
    const Vd cg = Pack(dc);
    AdamStep(&cp, cg, &cm, &cv, critic_lr, t);
    critic = Unpack(cp.cast<float>(), {obs, l1 + act, l2}, {l1, l2, 1});
    // Actor gradient of -sum Q(s, mu(s)) with the updated critic.
    RefNet da = actor;
    for (auto& l : da.layers) {
      l.w.setZero();
      l.b.setZero();
    }
    for (int j = 0; j < batch; ++j) {
      const Vd mu = Actor(actor, s.col(j), &h1, &h2);
      Critic(critic, s.col(j), mu, &g1, &x2, &g2);
      Vd dz2 = critic.layers[2].w.transpose() * -1.0;
      for (int i = 0; i < l2; ++i) dz2[i] *= g2[i] > 0 ? 1 : 0;
      const Vd dmu = (critic.layers[1].w.transpose() * dz2).tail(act);
      Vd dz3 = dmu.array() * (1 - mu.array().square());
      da.layers[2].w += dz3 * h2.transpose();
      da.layers[2].b += dz3;
      Vd dzh2 = actor.layers[2].w.transpose() * dz3;
      for (int i = 0; i < l2; ++i) dzh2[i] *= h2[i] > 0 ? 1 : 0;
      da.layers[1].w += dzh2 * h1.transpose();
      da.layers[1].b += dzh2;
      Vd dzh1 = actor.layers[1].w.transpose() * dzh2;
      for (int i = 0; i < l1; ++i) dzh1[i] *= h1[i] > 0 ? 1 : 0;
      da.layers[0].w += dzh1 * s.col(j).transpose();
      da.layers[0].b += dzh1;
    }
    Vd ap = Pack(actor);
    const Vd ag = Pack(da);
    AdamStep(&ap, ag, &am, &av, actor_lr, t);
    actor = Unpack(ap.cast<float>(), {obs, l1, l2}, {l1, l2, act});
    // Soft target update every update (target_interval 1).
    const Vd at = tau * ap + (1 - tau) * Pack(actor_t);
    const Vd ct = tau * cp + (1 - tau) * Pack(critic_t);
    actor_t = Unpack(at.cast<float>(), {obs, l1, l2}, {l1, l2, act});
    critic_t = Unpack(ct.cast<float>(), {obs, l1 + act, l2}, {l1, l2, 1});
    return {cg, ag};
  }
};

TEST(DdpgTest, UpdateMatchesHandComputedReference) {
  DdpgConfig c;
  c.layer1 = 3;
  c.layer2 = 2;
  c.batch_size = 4;
  c.gamma = 0.9;
  c.reward_scale = 0.5;
  c.tau = 0.5;
  c.target_interval = 1;
  c.actor_lr = 0.01;
  c.critic_lr = 0.02;
  Ddpg ddpg(c, 2, 1, 11);
  Rng rng(5);
  // Different targets, so that the target path is exercised.
  for (int i = 0; i < ddpg.critic_target().size(); ++i) {
    ddpg.critic_target()[i] += float(rng.Uniform(-0.3, 0.3));
  }
  for (int i = 0; i < ddpg.actor_target().size(); ++i) {
    ddpg.actor_target()[i] += float(rng.Uniform(-0.3, 0.3));
  }
  RefDdpg ref;
  ref.actor = Unpack(ddpg.actor().params(), {2, 3, 2}, {3, 2, 1});
  ref.critic = Unpack(ddpg.critic().params(), {2, 4, 2}, {3, 2, 1});
  ref.actor_t = Unpack(ddpg.actor_target(), {2, 3, 2}, {3, 2, 1});
  ref.critic_t = Unpack(ddpg.critic_target(), {2, 4, 2}, {3, 2, 1});
  ref.am = ref.av = Vd::Zero(ddpg.actor().parameter_count());
  ref.cm = ref.cv = Vd::Zero(ddpg.critic().parameter_count());
  for (int update = 0; update < 3; ++update) {
    FillBatch(&ddpg.batch(), &rng);
    const Minibatch& b = ddpg.batch();
    const auto [cg, ag] = ref.Update(
        b.obs.cast<double>(), b.action.cast<double>(),
        b.reward.transpose().cast<double>(), b.next_obs.cast<double>(),
        b.continuation.transpose().cast<double>());
    const Ddpg::UpdateResult result = ddpg.Update();
    ASSERT_TRUE(result.finite);
    EXPECT_LT((ddpg.critic().grads().cast<double>() - cg).cwiseAbs().maxCoeff(),
              1e-5);
    EXPECT_LT((ddpg.actor().grads().cast<double>() - ag).cwiseAbs().maxCoeff(),
              1e-5);
    EXPECT_LT((ddpg.critic().params().cast<double>() - Pack(ref.critic))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-5);
    EXPECT_LT((ddpg.actor().params().cast<double>() - Pack(ref.actor))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-5);
    EXPECT_LT((ddpg.actor_target().cast<double>() - Pack(ref.actor_t))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-5);
    EXPECT_LT((ddpg.critic_target().cast<double>() - Pack(ref.critic_t))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-5);
  }
  // The gradients were not trivially zero.
  EXPECT_GT(ddpg.actor().grads().norm(), 1e-3);
  EXPECT_GT(ddpg.critic().grads().norm(), 1e-3);
}

TEST(DdpgTest, TargetsStartAsCopyAndUpdateEveryInterval) {
  DdpgConfig c;
  c.layer1 = 8;
  c.layer2 = 4;
  c.batch_size = 4;
  c.target_interval = 3;
  c.tau = 0.25;
  Ddpg ddpg(c, 3, 1, 1);
  EXPECT_EQ(ddpg.actor_target(), ddpg.actor().params());
  EXPECT_EQ(ddpg.critic_target(), ddpg.critic().params());
  Rng rng(2);
  for (int u = 1; u <= 6; ++u) {
    const Eigen::VectorXf before = ddpg.actor_target();
    FillBatch(&ddpg.batch(), &rng);
    ddpg.Update();
    if (u % 3 == 0) {
      const Eigen::VectorXf expected =
          before + 0.25f * (ddpg.actor().params() - before);
      EXPECT_TRUE(ddpg.actor_target().isApprox(expected, 1e-6f)) << u;
    } else {
      EXPECT_EQ(ddpg.actor_target(), before) << u;
    }
  }
  EXPECT_EQ(ddpg.updates(), 6);
  // The original's initialisation mixes in an independent draw.
  c.grl_target_init = true;
  Ddpg grl(c, 3, 1, 1);
  EXPECT_EQ(grl.actor().params(), Ddpg(c, 3, 1, 1).actor().params());
  EXPECT_GT((grl.actor_target() - grl.actor().params()).norm(), 0.1);
}

}  // namespace
}  // namespace hbf
