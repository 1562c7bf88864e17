#include "common/bus_params.h"

#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <boost/program_options.hpp>

#include "common/command_line.h"
#include "common/lcm_bus.h"
#include "common/number_parse.h"

namespace hbf {
namespace {

namespace po = boost::program_options;

BusParams Parse(std::vector<const char*> args, bool receive_buffer = true) {
  BusParams params;
  po::options_description description("test");
  description.add_options()("help,h", "print this help");
  AddBusOptions(&description, &params, "LCM URL of the run", receive_buffer);
  args.insert(args.begin(), "prog");
  EXPECT_TRUE(ParseCommandLine(static_cast<int>(args.size()), args.data(),
                               description));
  return params;
}

TEST(BusParamsTest, TheDefaultsAreTheRunsOnThisHost) {
  const BusParams params = Parse({});
  EXPECT_EQ(params.lcm_url, kDefaultLcmUrl);
  EXPECT_EQ(params.key_file, "");
  EXPECT_FALSE(params.insecure);
  EXPECT_EQ(params.recv_buf_size, kDefaultReceiveBufferBytes);
  EXPECT_NO_THROW(CheckBusParams(params));
}

TEST(BusParamsTest, EveryProgramTakesTheSameOptions) {
  const BusParams params =
      Parse({"--lcm-url", "udpm://239.255.76.67:7700?ttl=1", "--insecure",
             "--recv-buf-size", "4096"});
  EXPECT_EQ(params.lcm_url, "udpm://239.255.76.67:7700?ttl=1");
  EXPECT_TRUE(params.insecure);
  EXPECT_EQ(params.recv_buf_size, 4096);
  EXPECT_NO_THROW(CheckBusParams(params));
  // A program without a receive buffer of its own refuses the option.
  EXPECT_THROW(Parse({"--recv-buf-size", "4096"}, false), ConfigError);
}

TEST(BusParamsTest, ABadUrlOrATtlOneRunWithoutAKeyIsRefusedBeforeTheBus) {
  BusParams params;
  params.lcm_url = "http://example";
  EXPECT_THROW(CheckBusParams(params), std::invalid_argument);
  params.lcm_url = "udpm://239.255.76.67:7700?ttl=1";
  try {
    CheckBusParams(params);
    FAIL() << "ttl=1 without a key";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ttl=1"), std::string::npos)
        << e.what();
  }
  params.key_file = "/no/such/key";
  EXPECT_THROW(CheckBusParams(params), std::invalid_argument);
}

TEST(BusParamsTest, OpenBusConnectsToTheUrl) {
  BusParams params;
  params.lcm_url = "memq://";
  const std::unique_ptr<LcmBus> bus = OpenBus(params, "[test]");
  ASSERT_NE(bus, nullptr);
  EXPECT_EQ(bus->url(), "memq://");
}

}  // namespace
}  // namespace hbf
