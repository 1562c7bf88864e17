#include "run/outcome.h"

#include <gtest/gtest.h>

namespace hbf {
namespace {

TEST(OutcomeTest, EachOutcomeHasItsStatusExitCodeAndLine) {
  const Outcome done = Outcome::Completed();
  EXPECT_TRUE(done.completed());
  EXPECT_EQ(done.run_end_status(), run_end_t::COMPLETED);
  EXPECT_EQ(done.exit_code(), kExitOk);
  EXPECT_EQ(done.status_line(), "completed");

  const Outcome stopped = Outcome::StoppedBySignal(2);
  EXPECT_EQ(stopped.run_end_status(), run_end_t::STOPPED);
  EXPECT_EQ(stopped.exit_code(), kExitStopped);
  EXPECT_EQ(stopped.status_line(), "stopped: stopped by signal 2");

  const Outcome failed = Outcome::Failed("arbiter lost: silent for 5.1 s");
  EXPECT_FALSE(failed.completed());
  EXPECT_EQ(failed.run_end_status(), run_end_t::FAILED);
  EXPECT_EQ(failed.exit_code(), kExitFailure);
  EXPECT_EQ(failed.status_line(), "failed: arbiter lost: silent for 5.1 s");
}

TEST(OutcomeTest, ACompletedRunWithoutSomeMembersSaysSoAndExitsFour) {
  const Outcome lost =
      Outcome::CompletedWithoutMembers("member 3 was lost for 80 steps");
  EXPECT_TRUE(lost.completed());
  // The learners still end normally on the run end...
  EXPECT_EQ(lost.run_end_status(), run_end_t::COMPLETED);
  // ... but the run's exit code and status say it was not complete.
  EXPECT_EQ(lost.exit_code(), kExitMembersLost);
  EXPECT_EQ(lost.exit_code(), 4);
  EXPECT_EQ(lost.status_line(),
            "completed, but member 3 was lost for 80 steps");
}

TEST(OutcomeTest, ACompletedRunWithIncidentsNamesThemAndItsKeyDecidesTheCode) {
  const Outcome counted = Outcome::CompletedBut(
      "66 ticks were skipped (the sim did not run for 2.0 s)", true);
  EXPECT_EQ(counted.run_end_status(), run_end_t::COMPLETED);
  EXPECT_EQ(counted.exit_code(), kExitMembersLost);
  EXPECT_EQ(counted.status_line(),
            "completed, but 66 ticks were skipped (the sim did not run for "
            "2.0 s)");
  // Allowed by the user (run.max_skipped_ticks): named, but a success.
  const Outcome allowed = Outcome::CompletedBut(
      "3 ticks were skipped (the sim came to them more than a period late)",
      false);
  EXPECT_EQ(allowed.exit_code(), kExitOk);
  EXPECT_EQ(allowed.status_line().rfind("completed, but 3 ticks", 0), 0u);
}

TEST(OutcomeTest, TheWireValuesAreTheDocumentedOnes) {
  // docs/protocol.md: run_end_t.status 0 completed, 1 stopped, 2 failed.
  EXPECT_EQ(run_end_t::COMPLETED, 0);
  EXPECT_EQ(run_end_t::STOPPED, 1);
  EXPECT_EQ(run_end_t::FAILED, 2);
}

}  // namespace
}  // namespace hbf
