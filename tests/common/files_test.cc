// Tests common/files.cc.
#include "common/files.h"

#include <dirent.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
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

// While it lives, files of this process cannot grow past `bytes`: a write
// across the limit is cut short and the next one fails with EFBIG, as on a
// disk that fills up in the middle of a row.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &saved_);
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limit = saved_;
    limit.rlim_cur = bytes;
    EXPECT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0) << std::strerror(errno);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, old_handler_);
  }

 private:
  rlimit saved_{};
  void (*old_handler_)(int) = SIG_DFL;
};

// The file names in `dir`.
std::string Listing(const std::string& dir) {
  std::string names;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d)) {
      const std::string name = e->d_name;
      if (name != "." && name != "..") names += name + " ";
    }
    ::closedir(d);
  }
  return names;
}

TEST(FilesTest, CsvRowCutShortIsRemovedSoTheFileHoldsWholeRows) {
  const std::string path = ::testing::TempDir() + "/files_test_short.csv";
  CsvWriter csv(path, {"a", "b"});
  csv.WriteRow({"1", "2"});  // 8 bytes with the header
  {
    const FileSizeLimit limit(10);  // "333,444\n" gets 2 of its 8 bytes
    try {
      csv.WriteRow({"333", "444"});
      FAIL() << "a row cut short must throw";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()),
                "cannot write '" + path + "': " + std::strerror(EFBIG));
    }
    // A reader never sees the half row.
    EXPECT_EQ(ReadFile(path), "a,b\n1,2\n");
  }
  // Once there is room again, rows go on whole after the last whole row.
  csv.WriteRow({"5", "6"});
  EXPECT_EQ(ReadFile(path), "a,b\n1,2\n5,6\n");
}

TEST(FilesTest, CsvOnAFullDeviceThrowsNamingTheFileAndTheErrno) {
  try {
    CsvWriter csv("/dev/full", {"a", "b"});
    FAIL() << "writing to /dev/full must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot write '/dev/full': No space left on device");
  }
}

TEST(FilesTest, FailedAtomicWriteNamesTheFileAndLeavesNoTemporary) {
  const std::string dir = ::testing::TempDir() + "/files_test_atomic";
  MakeDirectories(dir);
  const std::string path = dir + "/status";
  WriteFileAtomically(path, "running\n");
  {
    const FileSizeLimit limit(16);
    try {
      WriteFileAtomically(path, std::string(100, 'x'));
      FAIL() << "a write past the limit must throw";
    } catch (const std::runtime_error& e) {
      // The file asked for, not the temporary the caller never named.
      EXPECT_EQ(std::string(e.what()),
                "cannot write '" + path + "': " + std::strerror(EFBIG));
    }
  }
  EXPECT_EQ(ReadFile(path), "running\n");
  EXPECT_EQ(Listing(dir), "status ");
}

TEST(FilesTest, OverwriteInPlaceNeedsNoNewFile) {
  const std::string dir = ::testing::TempDir() + "/files_test_in_place";
  MakeDirectories(dir);
  const std::string path = dir + "/status";
  WriteFileAtomically(path, "running\n");
  OverwriteFileInPlace(path, "failed: a long reason\n");
  EXPECT_EQ(ReadFile(path), "failed: a long reason\n");
  OverwriteFileInPlace(path, "done\n");  // shorter: the old tail goes
  EXPECT_EQ(ReadFile(path), "done\n");
  EXPECT_EQ(Listing(dir), "status ");
  EXPECT_THROW(OverwriteFileInPlace(dir + "/absent", "x"), std::runtime_error);
}

// A resumed run's files lose the rows after its checkpoint set.
TEST(FilesTest, CsvRowsAreCutBackByAColumnOrACount) {
  const std::string dir = ::testing::TempDir() + "/files_test/cut";
  MakeDirectories(dir);
  const std::string path = dir + "/episodes.csv";
  WriteFileAtomically(path,
                      "episode,test,return\n0,0,-5\n1,1,-4\n2,0,-3\n3,0,-2\n"
                      "4,0,-1");  // the last row cut off by a crash
  EXPECT_EQ(CutCsvRows(path, "episode", 2), 2);
  EXPECT_EQ(ReadFile(path), "episode,test,return\n0,0,-5\n1,1,-4\n");
  EXPECT_EQ(CutCsvRows(path, "return", -4), 1);  // any integer column
  EXPECT_EQ(ReadFile(path), "episode,test,return\n0,0,-5\n");
  EXPECT_EQ(CutCsvRows(dir + "/absent.csv", "episode", 0), 0);
  try {
    CutCsvRows(path, "step", 1);
    ADD_FAILURE() << "a missing column was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no column 'step'"),
              std::string::npos);
  }
  WriteFileAtomically(path, "episode,x\n0,1\nzero,2\n");
  EXPECT_THROW(CutCsvRows(path, "episode", 1), std::runtime_error);
  WriteFileAtomically(path, "a,b\n1,2\n3,4\n5,6\n");
  EXPECT_EQ(KeepCsvRows(path, 1), 2);
  EXPECT_EQ(ReadFile(path), "a,b\n1,2\n");
  EXPECT_EQ(KeepCsvRows(path, 5), 0);
}

TEST(FilesTest, SameFolderComparesWhatTheNamesPointTo) {
  const std::string dir = ::testing::TempDir() + "/files_test/same";
  MakeDirectories(dir + "/sub");
  EXPECT_TRUE(SameFolder(dir, dir + "/sub/.."));
  EXPECT_FALSE(SameFolder(dir, dir + "/sub"));
  EXPECT_FALSE(SameFolder(dir, dir + "/absent"));
}

}  // namespace
}  // namespace hbf
