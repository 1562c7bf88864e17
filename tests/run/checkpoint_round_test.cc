#include "run/checkpoint_round.h"

#include <gtest/gtest.h>

namespace hbf {
namespace {

constexpr int64_t kResendUs = 100'000;
constexpr int64_t kTimeoutUs = 5'000'000;

run_checkpoint_t Request() {
  run_checkpoint_t r{};
  r.run_id = 5;
  r.set = 20;
  r.last_step = 2099;
  r.transitions = 1800;
  return r;
}

checkpoint_done_t Done(int member, const std::string& error = "") {
  checkpoint_done_t d{};
  d.run_id = 5;
  d.set = 20;
  d.role = member < 0 ? checkpoint_done_t::ROLE_ARBITER
                      : checkpoint_done_t::ROLE_LEARNER;
  d.member = member;
  d.file = error.empty() ? (member < 0 ? std::string("arbiter")
                                       : "member_" + std::to_string(member))
                         : "";
  d.error = error;
  return d;
}

TEST(CheckpointRoundTest, TheSetIsDoneWhenTheArbiterAndEveryMemberWrote) {
  CheckpointRound round(Request(), {0, 1, 3}, 0, kResendUs, kTimeoutUs);
  EXPECT_EQ(round.Poll(1), CheckpointRound::Wait::kWaiting);
  round.OnDone(Done(0));
  round.OnDone(Done(3));
  round.OnDone(Done(-1));
  EXPECT_EQ(round.Poll(2), CheckpointRound::Wait::kWaiting);
  round.OnDone(Done(1));
  round.OnDone(Done(1));  // a repeat changes nothing
  EXPECT_EQ(round.Poll(3), CheckpointRound::Wait::kDone);
  EXPECT_EQ(round.Files(), (std::vector<std::string>{"member_0", "member_1",
                                                     "member_3", "arbiter"}));
}

TEST(CheckpointRoundTest, TheRequestIsRepeatedUntilAnswered) {
  CheckpointRound round(Request(), {0}, 0, kResendUs, kTimeoutUs);
  EXPECT_EQ(round.Poll(kResendUs - 1), CheckpointRound::Wait::kWaiting);
  EXPECT_EQ(round.Poll(kResendUs), CheckpointRound::Wait::kResend);
  EXPECT_EQ(round.Poll(kResendUs + 1), CheckpointRound::Wait::kWaiting);
  EXPECT_EQ(round.Poll(2 * kResendUs), CheckpointRound::Wait::kResend);
}

TEST(CheckpointRoundTest, AnswersOfAnotherRunSetOrMemberCountForNothing) {
  CheckpointRound round(Request(), {0}, 0, kResendUs, kTimeoutUs);
  checkpoint_done_t other_run = Done(0);
  other_run.run_id = 6;
  checkpoint_done_t other_set = Done(-1);
  other_set.set = 10;
  round.OnDone(other_run);
  round.OnDone(other_set);
  round.OnDone(Done(7));  // not asked
  round.OnDone(Done(-1));
  EXPECT_EQ(round.Poll(1), CheckpointRound::Wait::kWaiting);
  round.OnDone(Done(0));
  EXPECT_EQ(round.Poll(2), CheckpointRound::Wait::kDone);
}

TEST(CheckpointRoundTest, AFailedPartFailsTheSetNamingWho) {
  CheckpointRound round(Request(), {0, 1}, 0, kResendUs, kTimeoutUs);
  round.OnDone(Done(1, "cannot write 'x': No space left on device"));
  EXPECT_EQ(round.Poll(1), CheckpointRound::Wait::kFailed);
  EXPECT_EQ(round.failure(),
            "member 1: cannot write 'x': No space left on device");
}

TEST(CheckpointRoundTest, ASilentPartTimesOutNamingWho) {
  CheckpointRound round(Request(), {0, 1, 2}, 0, kResendUs, kTimeoutUs);
  round.OnDone(Done(1));
  EXPECT_NE(round.Poll(kTimeoutUs), CheckpointRound::Wait::kFailed);
  EXPECT_EQ(round.Poll(kTimeoutUs + 1), CheckpointRound::Wait::kFailed);
  EXPECT_EQ(round.failure(),
            "no answer from the arbiter, member 0, member 2 within 5 s");
}

TEST(CheckpointRoundTest, AMemberLostMeanwhileHasNoPartInTheSet) {
  CheckpointRound round(Request(), {0, 1, 2}, 0, kResendUs, kTimeoutUs);
  round.OnDone(Done(0));
  round.OnDone(Done(-1));
  EXPECT_FALSE(round.MemberLost(0));  // it already wrote its part
  EXPECT_FALSE(round.MemberLost(9));  // never asked
  EXPECT_TRUE(round.MemberLost(1));
  EXPECT_EQ(round.Poll(1), CheckpointRound::Wait::kWaiting);
  round.OnDone(Done(2));
  EXPECT_EQ(round.Poll(2), CheckpointRound::Wait::kDone);
  EXPECT_EQ(round.members(), (std::vector<int>{0, 2}));
  EXPECT_EQ(round.Files(),
            (std::vector<std::string>{"member_0", "member_2", "arbiter"}));
}

}  // namespace
}  // namespace hbf
