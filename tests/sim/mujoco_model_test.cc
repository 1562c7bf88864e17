#include "sim/mujoco_model.h"

#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace hbf {
namespace {

const char kModel[] = HBF_SOURCE_DIR "/sim/models/half_cheetah.xml";

TEST(MujocoModelTest, Fnv1a64MatchesReferenceVectors) {
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST(MujocoModelTest, LoadsAndHashesTheFile) {
  const auto model = MujocoModel::LoadXml(kModel);
  EXPECT_EQ(model->Path(), kModel);
  EXPECT_EQ(model->Hash(), FileHashHex(kModel));
  EXPECT_EQ(model->Hash().size(), 16u);
  EXPECT_EQ(model->Hash().find_first_not_of("0123456789abcdef"),
            std::string::npos);
  MujocoData a(model), b(model);  // one model, two data
  EXPECT_NE(a.get(), b.get());
  EXPECT_EQ(&a.model(), model.get());
}

TEST(MujocoModelTest, ReportsTheLinkedVersion) {
  EXPECT_EQ(MujocoVersion(), "2.2.2");
}

TEST(MujocoModelTest, UnreadableOrInvalidFilesThrow) {
  EXPECT_THROW(MujocoModel::LoadXml("/nonexistent/model.xml"),
               std::runtime_error);
  const std::string path = ::testing::TempDir() + "/bad_model.xml";
  std::ofstream(path) << "<mujoco><worldbody><body><joint range='0 1'/>"
                         "<geom size='0.1'/></body></worldbody></mujoco>";
  try {
    MujocoModel::LoadXml(path);
    FAIL() << "expected a compile error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
}

}  // namespace
}  // namespace hbf
