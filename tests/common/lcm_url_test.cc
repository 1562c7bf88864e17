#include "common/lcm_url.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace hbf {
namespace {

TEST(LcmUrlTest, ValidationAndReceiveBuffer) {
  EXPECT_EQ(WithReceiveBuffer("udpm://239.255.76.67:7667?ttl=0", 4096),
            "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4096");
  EXPECT_EQ(WithReceiveBuffer("udpm://239.255.76.67:7667", 4096),
            "udpm://239.255.76.67:7667?recv_buf_size=4096");
  EXPECT_EQ(WithReceiveBuffer("memq://", 4096), "memq://");
  EXPECT_EQ(LcmUrlTtl("udpm://239.255.76.67:7667?ttl=1"), 1);
  EXPECT_EQ(LcmUrlTtl("udpm://239.255.76.67:7667"), 0);
  EXPECT_NO_THROW(ValidateLcmUrl(kDefaultLcmUrl));
  EXPECT_THROW(ValidateLcmUrl("udpm://239.255.76.67:7667?ttl=32"),
               std::invalid_argument);
  EXPECT_THROW(ValidateLcmUrl("http://example"), std::invalid_argument);
  EXPECT_THROW(ValidateLcmUrl("udpm://239.255.76.67:7667?ttl=x"),
               std::invalid_argument);
}

TEST(LcmUrlTest, UdpmPort) {
  EXPECT_EQ(UdpmPort("udpm://239.255.76.67:7667?ttl=0"), 7667);
  EXPECT_EQ(UdpmPort("udpm://239.255.76.67:7700"), 7700);
  EXPECT_EQ(UdpmPort("udpm://239.255.76.67?ttl=1"), 7667);
  EXPECT_EQ(UdpmPort("udpm://"), 7667);
  EXPECT_EQ(UdpmPort("udpm://239.255.76.67:x"), -1);
  EXPECT_EQ(UdpmPort("udpm://239.255.76.67:70000"), -1);
  EXPECT_EQ(UdpmPort("memq://"), -1);
}

TEST(LcmUrlTest, UdpmGroupAndReceiveBuffer) {
  EXPECT_EQ(UdpmGroup("udpm://239.255.76.68:7667?ttl=0"), "239.255.76.68");
  EXPECT_EQ(UdpmGroup("udpm://239.255.76.69?ttl=1"), "239.255.76.69");
  EXPECT_EQ(UdpmGroup("udpm://"), "239.255.76.67");
  EXPECT_EQ(UdpmGroup("udpm://:7700"), "239.255.76.67");
  EXPECT_EQ(UdpmGroup("memq://"), "");
  EXPECT_EQ(UdpmReceiveBufferBytes("udpm://239.255.76.67:7667?ttl=0&"
                                   "recv_buf_size=4194304"),
            4194304);
  EXPECT_EQ(UdpmReceiveBufferBytes("udpm://239.255.76.67:7667?ttl=0"), 0);
  EXPECT_EQ(UdpmReceiveBufferBytes("udpm://?recv_buf_size=x"), 0);
  EXPECT_EQ(UdpmReceiveBufferBytes("udpm://?recv_buf_size=99999999999"), 0);
  EXPECT_EQ(UdpmReceiveBufferBytes("tcpq://?recv_buf_size=1"), 0);
}

}  // namespace
}  // namespace hbf
