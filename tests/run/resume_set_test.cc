#include "run/resume_set.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "common/files.h"

namespace hbf {
namespace {

std::string FreshRun(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/hbf_resume_set_" + name;
  std::system(("rm -rf '" + dir + "'").c_str());
  MakeDirectories(ResumeDir(dir));
  return dir;
}

void Write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

bool Exists(const std::string& path) {
  return ::access(path.c_str(), F_OK) == 0;
}

// Writes set `set` of a 2-member run: its files, then its manifest.
ResumeManifest CommitSet(const std::string& run, int64_t set) {
  const std::string dir = ResumeDir(run);
  ResumeManifest m;
  m.run_id = 42;
  m.set = set;
  m.next_step = set * 101;
  m.transitions = set * 100;
  m.learning_steps = set * 100;
  m.learning_episodes = set;
  m.members = {0, 1};
  for (const std::string& name :
       {SimStateFile(set), ArbiterStateFile(set), MemberSetFile(0, set),
        MemberSetFile(1, set)}) {
    Write(dir + "/" + name, name + " of set " + std::to_string(set));
    m.files.push_back(DescribeSetFile(dir, name));
  }
  WriteManifest(dir, m);
  return m;
}

TEST(ResumeSetTest, NamesSayTheSetAndWhoWroteIt) {
  EXPECT_EQ(SetStem(40), "set_000040");
  EXPECT_EQ(SimStateFile(40), "sim.set_000040.state");
  EXPECT_EQ(ArbiterStateFile(7), "arbiter.set_000007.state");
  EXPECT_EQ(MemberSetFile(3, 40), "member_03.set_000040.ckpt");
  EXPECT_EQ(ManifestFile(40), "set_000040.manifest");
}

TEST(ResumeSetTest, AManifestRoundTrips) {
  ResumeManifest m;
  m.run_id = 9;
  m.set = 12;
  m.next_step = 1234;
  m.transitions = 1100;
  m.learning_steps = 1100;
  m.learning_episodes = 11;
  m.members = {0, 2, 5};
  m.files = {{"sim.set_000012.state", 600, 0xdeadbeef}};
  const ResumeManifest back = ParseManifest(FormatManifest(m), "test");
  EXPECT_EQ(back.run_id, 9);
  EXPECT_EQ(back.set, 12);
  EXPECT_EQ(back.next_step, 1234);
  EXPECT_EQ(back.transitions, 1100);
  EXPECT_EQ(back.members, m.members);
  ASSERT_EQ(back.files.size(), 1u);
  EXPECT_EQ(back.files[0].crc32, 0xdeadbeefu);
  EXPECT_EQ(back.files[0].bytes, 600);
}

TEST(ResumeSetTest, ABadManifestIsRefusedNamingTheLine) {
  const auto why = [](const std::string& text) {
    try {
      ParseManifest(text, "m");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(why("").find("empty"), std::string::npos);
  EXPECT_NE(why("something else 1\n").find("not a resume set manifest"),
            std::string::npos);
  EXPECT_NE(why("hbf_resume_set 99\n").find("format version 99"),
            std::string::npos);
  EXPECT_NE(why("hbf_resume_set 1\nset -3\n").find("line 2"),
            std::string::npos);
  EXPECT_NE(why("hbf_resume_set 1\nfile ../x 3 00000000\n").find("line 2"),
            std::string::npos);
  EXPECT_NE(why("hbf_resume_set 1\ncolour blue\n").find("unknown key"),
            std::string::npos);
  EXPECT_EQ(why("hbf_resume_set 1\nset 3\n"), "accepted");
}

TEST(ResumeSetTest, TheNewestCompleteSetIsFoundAndOlderOnesRemoved) {
  const std::string run = FreshRun("newest");
  EXPECT_FALSE(FindNewestSet(run).found);
  CommitSet(run, 10);
  CommitSet(run, 20);
  NewestSet newest = FindNewestSet(run);
  ASSERT_TRUE(newest.found);
  EXPECT_EQ(newest.manifest.set, 20);
  EXPECT_TRUE(newest.refused.empty());
  RemoveSetsBefore(ResumeDir(run), 20);
  EXPECT_FALSE(Exists(ResumeDir(run) + "/" + ManifestFile(10)));
  EXPECT_FALSE(Exists(ResumeDir(run) + "/" + MemberSetFile(1, 10)));
  EXPECT_TRUE(Exists(ResumeDir(run) + "/" + MemberSetFile(1, 20)));
}

// A run killed while it wrote a set: files without a manifest are no set,
// and a file that differs from its manifest makes the set unusable.
TEST(ResumeSetTest, AnIncompleteOrDamagedSetIsPassedOver) {
  const std::string run = FreshRun("damaged");
  const std::string dir = ResumeDir(run);
  CommitSet(run, 10);
  Write(dir + "/" + SimStateFile(20), "half written");
  Write(dir + "/" + MemberSetFile(0, 20), "half written");
  CommitSet(run, 30);
  Write(dir + "/" + MemberSetFile(1, 30), "changed after the manifest");
  const NewestSet newest = FindNewestSet(run);
  ASSERT_TRUE(newest.found);
  EXPECT_EQ(newest.manifest.set, 10);
  ASSERT_EQ(newest.refused.size(), 1u);
  EXPECT_NE(newest.refused[0].find("member_01.set_000030.ckpt differs"),
            std::string::npos)
      << newest.refused[0];
  // A missing file too.
  std::remove((dir + "/" + ArbiterStateFile(10)).c_str());
  const NewestSet none = FindNewestSet(run);
  EXPECT_FALSE(none.found);
  EXPECT_EQ(none.refused.size(), 2u);
}

TEST(ResumeSetTest, StateFilesAreFramedAndChecked) {
  const std::string run = FreshRun("framed");
  const std::string path = ResumeDir(run) + "/x.state";
  static const char kMagic[9] = "HBFTESTX";
  static const char kOther[9] = "HBFOTHER";
  Write(path, FrameStateFile(kMagic, "payload bytes"));
  EXPECT_EQ(ReadStateFile(path, kMagic), "payload bytes");
  EXPECT_THROW(ReadStateFile(path, kOther), std::runtime_error);
  std::string bytes = ReadFile(path);
  bytes[14] ^= 1;
  Write(path, bytes);
  try {
    ReadStateFile(path, kMagic);
    ADD_FAILURE() << "a damaged state file was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos);
  }
  EXPECT_THROW(ReadStateFile(path + ".missing", kMagic), std::runtime_error);
}

// A set written while a member was lost has no part of it: the set before,
// which has, stays for that member's restart; every other older set goes.
TEST(ResumeSetTest, PruningKeepsTheNewestPartOfAMemberTheNewestSetLacks) {
  const std::string run = FreshRun("prune");
  const std::string dir = ResumeDir(run);
  CommitSet(run, 10);
  CommitSet(run, 20);
  ResumeManifest without_1 = CommitSet(run, 30);
  without_1.members = {0};
  WriteManifest(dir, without_1);
  PruneSets(dir, without_1, 2);
  EXPECT_FALSE(Exists(dir + "/" + ManifestFile(10)));
  EXPECT_FALSE(Exists(dir + "/" + MemberSetFile(1, 10)));
  EXPECT_TRUE(Exists(dir + "/" + ManifestFile(20)));
  EXPECT_TRUE(Exists(dir + "/" + MemberSetFile(1, 20)));
  EXPECT_EQ(FindNewestSet(run).manifest.set, 30);
  EXPECT_EQ(FindNewestSet(run, 1).manifest.set, 20);
  EXPECT_EQ(FindNewestSet(run, 0).manifest.set, 30);
  EXPECT_FALSE(FindNewestSet(run, 5).found);
  // Once a newer set has member 1 again, the old one goes.
  const ResumeManifest all = CommitSet(run, 40);
  PruneSets(dir, all, 2);
  EXPECT_FALSE(Exists(dir + "/" + ManifestFile(20)));
  EXPECT_FALSE(Exists(dir + "/" + ManifestFile(30)));
  EXPECT_TRUE(Exists(dir + "/" + ManifestFile(40)));
}

TEST(ResumeSetTest, TheNewestPartOfAMemberInAFolderOfItsOwnIsFound) {
  // A learner on another host: its parts, no manifests.
  const std::string run = FreshRun("own_folder");
  const std::string dir = ResumeDir(run);
  EXPECT_EQ(NewestMemberPart(dir, 3), -1);
  Write(dir + "/" + MemberSetFile(3, 176), "part");
  Write(dir + "/" + MemberSetFile(3, 179), "part");
  Write(dir + "/" + MemberSetFile(2, 185), "another member's");
  Write(dir + "/" + MemberSetFile(3, 190) + ".tmp", "not committed");
  EXPECT_EQ(NewestMemberPart(dir, 3), 179);
  EXPECT_EQ(NewestMemberPart(dir, 2), 185);
  EXPECT_EQ(NewestMemberPart(dir, 13), -1);
  EXPECT_EQ(NewestMemberPart(run + "/missing", 3), -1);
  // A member removes its own older parts, never another member's (two
  // members of one run_members.sh share the folder).
  RemoveMemberPartsBefore(dir, 3, 179);
  EXPECT_FALSE(Exists(dir + "/" + MemberSetFile(3, 176)));
  EXPECT_TRUE(Exists(dir + "/" + MemberSetFile(3, 179)));
  RemoveMemberPartsBefore(dir, 2, 200);
  EXPECT_FALSE(Exists(dir + "/" + MemberSetFile(2, 185)));
  EXPECT_TRUE(Exists(dir + "/" + MemberSetFile(3, 179)));
}

}  // namespace
}  // namespace hbf
