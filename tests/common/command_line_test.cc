#include "common/command_line.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/number_parse.h"

namespace hbf {
namespace {

namespace po = boost::program_options;

po::options_description Options(int* count, std::string* name) {
  po::options_description description("test");
  description.add_options()("help,h", "print this help")(
      "count", po::value<int>(count)->required(), "a count")(
      "name", po::value<std::string>(name)->default_value("x"), "a name");
  return description;
}

bool Parse(const std::vector<const char*>& args, int* count,
           std::string* name) {
  std::vector<const char*> argv = {"prog"};
  argv.insert(argv.end(), args.begin(), args.end());
  return ParseCommandLine(static_cast<int>(argv.size()), argv.data(),
                          Options(count, name));
}

TEST(CommandLineTest, ParsesIntoTheOptionsVariables) {
  int count = 0;
  std::string name;
  EXPECT_TRUE(Parse({"--count", "3", "--name", "y"}, &count, &name));
  EXPECT_EQ(count, 3);
  EXPECT_EQ(name, "y");
}

TEST(CommandLineTest, HelpIsAskedBeforeRequiredOptionsAreChecked) {
  int count = 0;
  std::string name;
  testing::internal::CaptureStdout();
  EXPECT_FALSE(Parse({"--help"}, &count, &name));
  EXPECT_NE(testing::internal::GetCapturedStdout().find("a count"),
            std::string::npos);
}

TEST(CommandLineTest, ABadCommandLineIsAConfigErrorNamingIt) {
  int count = 0;
  std::string name;
  try {
    Parse({"--name", "y"}, &count, &name);
    FAIL() << "a missing required option";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("command line: "), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("count"), std::string::npos);
  }
  EXPECT_THROW(Parse({"--count", "x"}, &count, &name), ConfigError);
  EXPECT_THROW(Parse({"--count", "1", "--colour", "red"}, &count, &name),
               ConfigError);
}

}  // namespace
}  // namespace hbf
