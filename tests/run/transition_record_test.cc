#include "run/transition_record.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace hbf {
namespace {

std::string TempPath(const std::string& name) {
  const std::string path = ::testing::TempDir() + "/hbf_trec_" + name;
  std::remove(path.c_str());
  return path;
}

void AppendNumbered(TransitionRecordWriter* w, int i) {
  const float obs[3] = {i * 1.f, i * 2.f, i * 3.f};
  const float action[1] = {-0.5f * i};
  const float next[3] = {i + 0.25f, i + 0.5f, i + 0.75f};
  w->Append(obs, action, i * 0.1, next, i % 3 == 0);
}

std::vector<RecordedTransition> ReadAll(const std::string& path,
                                        int64_t count) {
  std::vector<RecordedTransition> all;
  ReadTransitionRecord(path, 7, 3, 1, count,
                       [&](const RecordedTransition& t) { all.push_back(t); });
  return all;
}

TEST(TransitionRecordTest, WhatIsAppendedIsReadBackBitForBit) {
  const std::string path = TempPath("roundtrip");
  {
    TransitionRecordWriter w(path, 7, 3, 1);
    for (int i = 0; i < 5; ++i) AppendNumbered(&w, i);
    EXPECT_EQ(w.count(), 5);
  }
  const auto all = ReadAll(path, 5);
  ASSERT_EQ(all.size(), 5u);
  EXPECT_EQ(all[4].observation, (std::vector<float>{4, 8, 12}));
  EXPECT_EQ(all[4].action, (std::vector<float>{-2}));
  EXPECT_EQ(all[4].reward, 4 * 0.1);
  EXPECT_EQ(all[4].next_observation, (std::vector<float>{4.25f, 4.5f, 4.75f}));
  EXPECT_TRUE(all[3].absorbing);
  EXPECT_FALSE(all[4].absorbing);
  // Fewer than all may be read.
  EXPECT_EQ(ReadAll(path, 2).size(), 2u);
}

TEST(TransitionRecordTest, ReopenedItIsCutBackToTheSetAndAppendedTo) {
  const std::string path = TempPath("cut");
  {
    TransitionRecordWriter w(path, 7, 3, 1);
    for (int i = 0; i < 6; ++i) AppendNumbered(&w, i);
  }
  {
    TransitionRecordWriter w(path, 7, 3, 1, /*keep=*/4);
    EXPECT_EQ(w.count(), 4);
    AppendNumbered(&w, 40);
    w.Flush();
  }
  const auto all = ReadAll(path, 5);
  EXPECT_EQ(all[3].observation[0], 3.f);
  EXPECT_EQ(all[4].observation[0], 40.f);
  EXPECT_THROW(ReadAll(path, 6), std::runtime_error);  // only 5 now
}

TEST(TransitionRecordTest, ARecordCutOffByACrashCountsItsWholeRecordsOnly) {
  const std::string path = TempPath("torn");
  {
    TransitionRecordWriter w(path, 7, 3, 1);
    for (int i = 0; i < 3; ++i) AppendNumbered(&w, i);
  }
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  ASSERT_EQ(::truncate(path.c_str(), st.st_size - 5), 0);
  EXPECT_EQ(ReadAll(path, 2).size(), 2u);
  EXPECT_THROW(ReadAll(path, 3), std::runtime_error);
  // A set that counts on more than the record holds is refused.
  EXPECT_THROW(TransitionRecordWriter(path, 7, 3, 1, 3), std::runtime_error);
  TransitionRecordWriter w(path, 7, 3, 1, 2);
  EXPECT_EQ(w.count(), 2);
}

TEST(TransitionRecordTest, AForeignRecordIsRefusedNamingWhy) {
  const std::string path = TempPath("foreign");
  {
    TransitionRecordWriter w(path, 7, 3, 1);
    AppendNumbered(&w, 1);
  }
  const auto message = [&](int64_t run, int obs, int act) {
    try {
      ReadTransitionRecord(path, run, obs, act, 1,
                           [](const RecordedTransition&) {});
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(8, 3, 1).find("of run 7, not run 8"), std::string::npos);
  EXPECT_NE(message(7, 4, 1).find("widths 3 x 1"), std::string::npos);
  EXPECT_EQ(message(7, 3, 1), "accepted");
  const std::string other = TempPath("other");
  FILE* f = std::fopen(other.c_str(), "w");
  std::fputs("not a record at all, but long enough for a header", f);
  std::fclose(f);
  EXPECT_THROW(
      ReadTransitionRecord(other, 7, 3, 1, 0, [](const RecordedTransition&) {}),
      std::runtime_error);
  EXPECT_THROW(ReadTransitionRecord(TempPath("missing"), 7, 3, 1, 0,
                                    [](const RecordedTransition&) {}),
               std::runtime_error);
}

}  // namespace
}  // namespace hbf
