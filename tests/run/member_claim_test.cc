#include "run/member_claim.h"

#include <gtest/gtest.h>

namespace hbf {
namespace {

using Verdict = MemberClaim::Verdict;
constexpr int8_t kLearner = 1;  // ready_t::ROLE_LEARNER

const ProcessIdentity kSelf{"h2", 200};
const ProcessIdentity kOther{"h1", 100};

TEST(MemberClaimTest, AnIdNobodyHoldsIsHeldAfterTheWindow) {
  MemberClaim claim(1, kSelf, 0);
  EXPECT_TRUE(claim.ClaimDue(0));
  EXPECT_FALSE(claim.ClaimDue(100'000));
  EXPECT_TRUE(claim.ClaimDue(250'000));  // repeated: a claim may be lost
  // Its own claims come back over the loop; other members' readies pass.
  claim.OnReady(kRoleClaim, 1, kSelf, 300'000);
  claim.OnReady(kLearner, 2, kOther, 300'000);
  claim.OnHeartbeat(2, 300'000);
  EXPECT_EQ(claim.Check(999'999), Verdict::kClaiming);
  EXPECT_EQ(claim.Check(1'000'000), Verdict::kAlone);
  EXPECT_FALSE(claim.ClaimDue(1'300'000));
  // Holding: its own heartbeats are no sign of another process.
  claim.OnHeartbeat(1, 1'400'000);
  EXPECT_EQ(claim.Check(1'400'000), Verdict::kAlone);
}

TEST(MemberClaimTest, AReadyOfAnotherProcessMeansTaken) {
  MemberClaim claim(1, kSelf, 0);
  claim.ClaimDue(0);
  claim.OnReady(kLearner, 1, kOther, 400'000);
  EXPECT_EQ(claim.Check(400'000), Verdict::kTaken);
  EXPECT_EQ(claim.taken_by(), "pid 100 on host h1");
  EXPECT_EQ(claim.Check(2'000'000), Verdict::kTaken);  // for good
}

TEST(MemberClaimTest, AHeartbeatOnItsChannelMeansTaken) {
  // The holder runs an older hbf that does not answer claims, or its
  // answer was lost: its heartbeats still tell, after a wait for a name.
  MemberClaim claim(1, kSelf, 0);
  claim.ClaimDue(0);
  claim.OnHeartbeat(1, 900'000);
  EXPECT_EQ(claim.Check(1'000'000), Verdict::kClaiming);  // not held
  claim.OnHeartbeat(1, 1'300'000);  // later ones do not move the wait
  EXPECT_EQ(claim.Check(1'399'999), Verdict::kClaiming);
  EXPECT_EQ(claim.Check(1'400'000), Verdict::kTaken);
  EXPECT_EQ(claim.taken_by(), "another process");
}

TEST(MemberClaimTest, AHeartbeatBeforeTheHoldersAnswerStillNamesTheHolder) {
  // The holder's heartbeat often comes before its answer to the first
  // claim (it failed so in one CI run): the refusal names the holder.
  MemberClaim claim(1, kSelf, 0);
  claim.ClaimDue(0);
  claim.OnHeartbeat(1, 20'000);
  EXPECT_EQ(claim.Check(20'000), Verdict::kClaiming);
  claim.OnReady(kLearner, 1, kOther, 60'000);
  EXPECT_EQ(claim.Check(60'000), Verdict::kTaken);
  EXPECT_EQ(claim.taken_by(), "pid 100 on host h1");
}

TEST(MemberClaimTest, OfTwoClaimingAtOnceTheSmallerKeepsIt) {
  MemberClaim larger(1, kSelf, 0);  // h2 > h1
  MemberClaim smaller(1, kOther, 0);
  larger.ClaimDue(0);
  smaller.ClaimDue(0);
  larger.OnReady(kRoleClaim, 1, kOther, 10);
  smaller.OnReady(kRoleClaim, 1, kSelf, 10);
  EXPECT_EQ(larger.Check(1'000'000), Verdict::kTaken);
  EXPECT_EQ(smaller.Check(1'000'000), Verdict::kAlone);
  // One host, two pids: the smaller pid keeps it.
  MemberClaim pid_a(3, {"h", 7}, 0), pid_b(3, {"h", 9}, 0);
  pid_a.ClaimDue(0);
  pid_b.ClaimDue(0);
  pid_a.OnReady(kRoleClaim, 3, {"h", 9}, 5);
  pid_b.OnReady(kRoleClaim, 3, {"h", 7}, 5);
  EXPECT_EQ(pid_a.Check(1'000'000), Verdict::kAlone);
  EXPECT_EQ(pid_b.Check(1'000'000), Verdict::kTaken);
  EXPECT_EQ(pid_b.taken_by(), "pid 7 on host h");
}

TEST(MemberClaimTest, AHolderAnswersEachClaimantAtMostOncePerRepeat) {
  MemberClaim holder(1, kOther, 0);
  holder.ClaimDue(0);
  ASSERT_EQ(holder.Check(1'000'000), Verdict::kAlone);
  holder.OnReady(kRoleClaim, 1, kSelf, 2'000'000);
  EXPECT_TRUE(holder.AnswerDue());
  EXPECT_FALSE(holder.AnswerDue());
  EXPECT_EQ(holder.claimant(), kSelf);
  holder.OnReady(kRoleClaim, 1, kSelf, 2'100'000);  // too soon
  EXPECT_FALSE(holder.AnswerDue());
  holder.OnReady(kRoleClaim, 1, kSelf, 2'300'000);
  EXPECT_TRUE(holder.AnswerDue());
  // Ready messages and claims for other members are not answered.
  holder.OnReady(kLearner, 1, kSelf, 3'000'000);
  holder.OnReady(kRoleClaim, 2, kSelf, 3'000'000);
  EXPECT_FALSE(holder.AnswerDue());
  // The claimant heard the answer: refused, naming the holder.
  MemberClaim claimant(1, kSelf, 2'000'000);
  claimant.ClaimDue(2'000'000);
  claimant.OnReady(kLearner, 1, kOther, 2'000'500);
  EXPECT_EQ(claimant.Check(2'000'500), Verdict::kTaken);
  EXPECT_EQ(claimant.taken_by(), "pid 100 on host h1");
}

TEST(DuplicateMembersTest, AClaimAnsweredByAnotherProcessIsADuplicate) {
  DuplicateMembers dups;
  EXPECT_FALSE(dups.OnReady(kRoleClaim, 1, kSelf, 0));
  const auto dup = dups.OnReady(kLearner, 1, kOther, 1000);
  ASSERT_TRUE(dup);
  EXPECT_EQ(dup->member, 1);
  EXPECT_EQ(dup->holder, kOther);
  EXPECT_EQ(dup->refused, kSelf);
  // Reported once, however often it repeats.
  EXPECT_FALSE(dups.OnReady(kRoleClaim, 1, kSelf, 250'000));
  EXPECT_FALSE(dups.OnReady(kLearner, 1, kOther, 251'000));
  EXPECT_EQ(dups.count(), 1);
}

TEST(DuplicateMembersTest, ARestartedLearnerIsNoDuplicate) {
  DuplicateMembers dups;
  // Its predecessor died; the new process claims, nobody answers, then it
  // is ready itself. Other members' readies do not matter.
  EXPECT_FALSE(dups.OnReady(kRoleClaim, 2, kSelf, 0));
  EXPECT_FALSE(dups.OnReady(kLearner, 3, kOther, 500'000));
  EXPECT_FALSE(dups.OnReady(kLearner, 2, kSelf, 1'000'000));
  // A ready long after a claim is no answer to it.
  EXPECT_FALSE(dups.OnReady(kRoleClaim, 4, kSelf, 0));
  EXPECT_FALSE(dups.OnReady(kLearner, 4, kOther, 10'000'000));
  EXPECT_EQ(dups.count(), 0);
}

TEST(DuplicateMembersTest, TwoClaimingAtOnceAreADuplicate) {
  DuplicateMembers dups;
  EXPECT_FALSE(dups.OnReady(kRoleClaim, 5, kSelf, 0));
  const auto dup = dups.OnReady(kRoleClaim, 5, kOther, 100);
  ASSERT_TRUE(dup);
  EXPECT_EQ(dup->holder, kOther);  // the smaller keeps it
  EXPECT_EQ(dup->refused, kSelf);
}

}  // namespace
}  // namespace hbf
