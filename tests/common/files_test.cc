// Tests common/files.cc.
#include "common/files.h"

#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

namespace hbf {
namespace {

TEST(FilesTest, AtomicWriteReplacesAndLeavesNoTemporary) {
  const std::string dir = ::testing::TempDir() + "/files_test/a/b";
  MakeDirectories(dir);
  const std::string path = dir + "/x.txt";
  WriteFileAtomically(path, "first");
  WriteFileAtomically(path, std::string("sec\0ond", 7));
  EXPECT_EQ(ReadFile(path), std::string("sec\0ond", 7));
  struct stat info {};
  EXPECT_NE(
      ::stat((path + ".tmp." + std::to_string(::getpid())).c_str(), &info), 0);
}

TEST(FilesTest, ErrorsNameTheFile) {
  try {
    ReadFile("/nonexistent/hbf.txt");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/hbf.txt"),
              std::string::npos);
  }
  EXPECT_THROW(WriteFileAtomically("/nonexistent/dir/x", "y"),
               std::runtime_error);
}

TEST(FilesTest, CsvRowsAreOnDiskAfterEachRow) {
  const std::string path = ::testing::TempDir() + "/files_test.csv";
  CsvWriter csv(path, {"a", "b"});
  csv.WriteRow({"1", FormatExact(0.1)});
  // Read while the writer is still open: the row must already be there.
  EXPECT_EQ(ReadFile(path), "a,b\n1,0.1\n");
  for (double x : {M_PI, 0.99, 1e-300, -4935.0 / 3.0, 5e-324}) {
    EXPECT_EQ(std::strtod(FormatExact(x).c_str(), nullptr), x);
  }
}

}  // namespace
}  // namespace hbf
