// Tests common/key_file.cc and common/run_key_policy.cc.
#include "common/key_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "common/run_key_policy.h"

namespace hbf {
namespace {

std::string Fresh(const std::string& name) {
  const std::string path = ::testing::TempDir() + "/key_file_test_" + name;
  std::remove(path.c_str());
  return path;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

RunKey SomeKey() {
  RunKey key{};
  for (size_t i = 0; i < key.size(); ++i) key[i] = static_cast<uint8_t>(i * 3);
  return key;
}

TEST(KeyFileTest, WrittenKeyReadsBackWithModeOwnerOnly) {
  const std::string path = Fresh("a");
  WriteKeyFile(path, SomeKey(), false);
  struct stat st {};
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_EQ(st.st_size, 32);
  EXPECT_EQ(ReadKeyFile(path), SomeKey());
}

TEST(KeyFileTest, AnExistingFileIsKeptUnlessForced) {
  const std::string path = Fresh("b");
  WriteKeyFile(path, SomeKey(), false);
  RunKey other = SomeKey();
  other[0] = 99;
  EXPECT_NE(ErrorOf([&] {
              WriteKeyFile(path, other, false);
            }).find("refusing to overwrite"),
            std::string::npos);
  EXPECT_EQ(ReadKeyFile(path), SomeKey());
  ASSERT_EQ(chmod(path.c_str(), 0644), 0);
  WriteKeyFile(path, other, true);
  EXPECT_EQ(ReadKeyFile(path), other);  // and 0600 again
}

TEST(KeyFileTest, BadKeyFilesAreRefusedWithTheReason) {
  EXPECT_NE(ErrorOf([] {
              ReadKeyFile(Fresh("missing"));
            }).find("make one with 'hbf-keygen FILE'"),
            std::string::npos);
  const std::string path = Fresh("c");
  WriteKeyFile(path, SomeKey(), false);
  ASSERT_EQ(chmod(path.c_str(), 0640), 0);
  const std::string open_to_group = ErrorOf([&] { ReadKeyFile(path); });
  EXPECT_NE(open_to_group.find("chmod 600"), std::string::npos)
      << open_to_group;
  EXPECT_NE(open_to_group.find("mode 640"), std::string::npos);
  ASSERT_EQ(chmod(path.c_str(), 0604), 0);
  EXPECT_NE(ErrorOf([&] { ReadKeyFile(path); }).find("chmod 600"),
            std::string::npos);
  for (const int size : {0, 31, 33, 64}) {
    const std::string wrong = Fresh("size");
    {
      std::ofstream out(wrong, std::ios::binary);
      out << std::string(static_cast<size_t>(size), 'k');
    }
    ASSERT_EQ(chmod(wrong.c_str(), 0600), 0);
    EXPECT_NE(ErrorOf([&] {
                ReadKeyFile(wrong);
              }).find("has " + std::to_string(size) + " bytes"),
              std::string::npos)
        << size;
  }
  EXPECT_NE(ErrorOf([] {
              ReadKeyFile(::testing::TempDir());
            }).find("not a regular file"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ReadKeyFile(""); }).find("no path"),
            std::string::npos);
}

TEST(RunKeyPolicyTest, TtlOneNeedsAKeyOrAnExplicitOptOut) {
  const std::string lan = "udpm://239.255.76.67:7700?ttl=1";
  const std::string host = "udpm://239.255.76.67:7700?ttl=0";
  const std::string refused = ErrorOf([&] { ResolveRunKey(lan, "", false); });
  EXPECT_NE(refused.find("hbf-keygen FILE"), std::string::npos) << refused;
  EXPECT_NE(refused.find("--key-file FILE"), std::string::npos) << refused;
  EXPECT_FALSE(ResolveRunKey(lan, "", true).has_value());
  EXPECT_FALSE(ResolveRunKey(host, "", false).has_value());
  EXPECT_FALSE(ResolveRunKey("memq://", "", false).has_value());
  const std::string path = Fresh("d");
  WriteKeyFile(path, SomeKey(), false);
  EXPECT_EQ(ResolveRunKey(lan, path, false), SomeKey());
  EXPECT_EQ(ResolveRunKey(host, path, false), SomeKey());
  EXPECT_NE(ErrorOf([&] { ResolveRunKey(lan, path, true); }).find("choose one"),
            std::string::npos);
  EXPECT_NE(InsecureWarning("[sim]", lan).find("[sim] WARNING: insecure"),
            std::string::npos);
}

}  // namespace
}  // namespace hbf
