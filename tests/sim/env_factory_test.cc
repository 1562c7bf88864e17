#include "sim/env_factory.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace hbf {
namespace {

EnvOptions Options(bool grl_compat) {
  EnvOptions options;
  options.grl_compat = grl_compat;
  options.half_cheetah_model = HBF_SOURCE_DIR "/sim/models/half_cheetah.xml";
  return options;
}

TEST(EnvFactoryTest, NamesInDocumentationOrder) {
  const std::vector<std::string> expected = {
      "pendulum", "cart_pole", "cart_double_pole", "half_cheetah"};
  EXPECT_EQ(EnvironmentNames(), expected);
}

TEST(EnvFactoryTest, EncodedDimensions) {
  const int plain[] = {3, 5, 6, 17};
  const int compat[] = {3, 5, 8, 17};
  for (size_t i = 0; i < EnvironmentNames().size(); ++i) {
    const std::string& name = EnvironmentNames()[i];
    const auto env = MakeEnvironment(name, Options(false));
    EXPECT_EQ(env->Spec().name, name);
    EXPECT_EQ(env->Spec().encoded_dim, plain[i]) << name;
    EXPECT_EQ(MakeEnvironment(name, Options(true))->Spec().encoded_dim,
              compat[i])
        << name;
    env->Seed(1);
    env->Reset(false);
    EXPECT_EQ(env->EncodedObservation().size(), plain[i]);
    EXPECT_EQ(env->Observation().size(), env->Spec().observation_dim);
    EXPECT_EQ(env->State().size(), env->Spec().state_dim);
    EXPECT_EQ(env->Spec().observation_min.size(), env->Spec().observation_dim);
  }
}

TEST(EnvFactoryTest, CartPoleCompatChangesTheDynamics) {
  auto plain = MakeEnvironment("cart_pole", Options(false));
  auto compat = MakeEnvironment("cart_pole", Options(true));
  plain->Seed(3);
  compat->Seed(3);
  plain->Reset(false);
  compat->Reset(false);
  for (int i = 0; i < 10; ++i) {
    plain->Step(Eigen::VectorXd::Constant(1, 10.0));
    compat->Step(Eigen::VectorXd::Constant(1, 10.0));
  }
  EXPECT_NE(plain->State(), compat->State());
}

TEST(EnvFactoryTest, UnknownNameListsTheAcceptedOnes) {
  try {
    MakeEnvironment("acrobot", EnvOptions{});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("acrobot"), std::string::npos);
    for (const std::string& name : EnvironmentNames()) {
      EXPECT_NE(message.find(name), std::string::npos) << name;
    }
  }
}

TEST(EnvFactoryTest, MissingModelFileIsARuntimeError) {
  EnvOptions options;
  options.half_cheetah_model = "/nonexistent/half_cheetah.xml";
  EXPECT_THROW(MakeEnvironment("half_cheetah", options), std::runtime_error);
}

}  // namespace
}  // namespace hbf
