// Tests common/settings.cc.
#include "common/settings.h"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace hbf {
namespace {

Settings MakeSettings() {
  return Settings({{"run.env", "pendulum", "environment"},
                   {"run.steps", "1000", "learning steps"},
                   {"run.grl_compat", "false", "quirks"},
                   {"ddpg.actor_lr", "0.0001", "actor learning rate"},
                   {"member.3.actor_lr", "", "override"},
                   {"arbiter.action_min", "-1,-2", "bounds"}});
}

TEST(SettingsTest, DefaultsAndTypedGetters) {
  Settings s = MakeSettings();
  EXPECT_EQ(s.GetChoice("run.env", {"pendulum", "cart_pole"}), "pendulum");
  EXPECT_EQ(s.GetInt("run.steps", 1, 1000000), 1000);
  EXPECT_FALSE(s.GetBool("run.grl_compat"));
  EXPECT_DOUBLE_EQ(s.GetDouble("ddpg.actor_lr", 0, 1), 1e-4);
  EXPECT_FALSE(s.Has("member.3.actor_lr"));
  EXPECT_EQ(s.GetDoubleList("arbiter.action_min"),
            (std::vector<double>{-1, -2}));
}

TEST(SettingsTest, IniTextSectionsOverrideDefaults) {
  Settings s = MakeSettings();
  s.ParseIniText("[run]\nsteps = 5e3\n# comment\n[member.3]\nactor_lr=1e-3\n",
                 "test.ini");
  EXPECT_EQ(s.GetInt("run.steps", 1, 1000000), 5000);
  EXPECT_DOUBLE_EQ(s.GetDouble("member.3.actor_lr", 0, 1), 1e-3);
}

TEST(SettingsTest, CommandLineOverridesFiles) {
  const std::string path = ::testing::TempDir() + "/settings_test.ini";
  std::ofstream(path) << "[run]\nsteps = 200\nenv = cart_pole\n";
  Settings s = MakeSettings();
  const char* argv[] = {"prog", "--config", path.c_str(), "--run.steps", "300"};
  std::string help;
  ASSERT_TRUE(s.ParseCommandLine(5, argv, &help));
  EXPECT_EQ(s.GetInt("run.steps", 1, 1000000), 300);
  EXPECT_EQ(s.GetString("run.env"), "cart_pole");
}

TEST(SettingsTest, HelpListsKeys) {
  Settings s = MakeSettings();
  const char* argv[] = {"prog", "--help"};
  std::string help;
  EXPECT_FALSE(s.ParseCommandLine(2, argv, &help));
  EXPECT_NE(help.find("run.steps"), std::string::npos);
}

TEST(SettingsTest, UnknownKeysAreRejectedWithTheirName) {
  Settings s = MakeSettings();
  try {
    s.ParseIniText("[run]\nstepz = 3\n", "bad.ini");
    FAIL() << "unknown key accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("run.stepz"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.ini"), std::string::npos);
  }
  const char* argv[] = {"prog", "--run.nonsense", "1"};
  EXPECT_THROW(s.ParseCommandLine(3, argv, nullptr), ConfigError);
}

TEST(SettingsTest, BadValuesNameKeyAndAcceptedValues) {
  Settings s = MakeSettings();
  s.Set("run.steps", "12abc");
  try {
    s.GetInt("run.steps", 1, 10);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("run.steps"), std::string::npos);
  }
  s.Set("run.steps", "11");
  EXPECT_THROW(s.GetInt("run.steps", 1, 10), ConfigError);
  s.Set("run.env", "moon");
  try {
    s.GetChoice("run.env", {"pendulum", "cart_pole"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("pendulum, cart_pole"),
              std::string::npos);
  }
  s.Set("ddpg.actor_lr", "nan");
  EXPECT_THROW(s.GetDouble("ddpg.actor_lr", 0, 1), ConfigError);
  s.Set("run.grl_compat", "maybe");
  EXPECT_THROW(s.GetBool("run.grl_compat"), ConfigError);
  EXPECT_THROW(s.ParseIniFile("/nonexistent/file.ini"), ConfigError);
}

TEST(SettingsTest, ToIniRoundTrips) {
  Settings s = MakeSettings();
  s.Set("member.3.actor_lr", "0.002");
  s.Set("run.steps", "77");
  const std::string text = s.ToIni();
  EXPECT_NE(text.find("[member.3]\nactor_lr = 0.002"), std::string::npos)
      << text;
  Settings t = MakeSettings();
  t.ParseIniText(text, "effective");
  EXPECT_EQ(t.ToIni(), text);
  EXPECT_EQ(t.GetInt("run.steps", 0, 100), 77);
}

}  // namespace
}  // namespace hbf

namespace hbf {
namespace {

TEST(SettingsTest, IncludedFilesAreOverriddenByTheIncludingFile) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "/settings_base.ini")
      << "[run]\nsteps = 100\nenv = cart_pole\n";
  std::ofstream(dir + "/settings_top.ini")
      << "include = settings_base.ini\n[run]\nsteps = 200\n";
  Settings s = MakeSettings();
  s.ParseIniFile(dir + "/settings_top.ini");
  EXPECT_EQ(s.GetInt("run.steps", 0, 1000), 200);
  EXPECT_EQ(s.GetString("run.env"), "cart_pole");
  std::ofstream(dir + "/settings_cycle.ini")
      << "include = settings_cycle.ini\n";
  EXPECT_THROW(s.ParseIniFile(dir + "/settings_cycle.ini"), ConfigError);
  std::ofstream(dir + "/settings_missing.ini") << "include = nowhere.ini\n";
  EXPECT_THROW(s.ParseIniFile(dir + "/settings_missing.ini"), ConfigError);
}

}  // namespace
}  // namespace hbf
