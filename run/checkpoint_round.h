#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "hbf/checkpoint_done_t.hpp"
#include "hbf/run_checkpoint_t.hpp"

namespace hbf {

/// hbf-sim's side of one whole-run checkpoint (docs/resume.md): the request
/// goes out, is repeated every resend period, and the set is complete when
/// the arbiter and every expected member said they wrote their part. A
/// member that answers with an error, or a round that times out, leaves
/// the set uncommitted (the previous one stays); the run goes on. Pure:
/// messages and the time in, what to do out.
class CheckpointRound {
 public:
  /// `members`: the learners whose part the set needs (those alive).
  CheckpointRound(const run_checkpoint_t& request, std::vector<int> members,
                  int64_t now_us, int64_t resend_us, int64_t timeout_us);

  enum class Wait {
    kWaiting,  // nothing to do yet
    kResend,   // publish request() again
    kDone,     // every part written
    kFailed,   // a part failed or did not come in time: failure()
  };
  Wait Poll(int64_t now_us);

  /// An answer on HBF_CHECKPOINT_DONE; answers of other runs or sets, and
  /// repeats, change nothing.
  void OnDone(const checkpoint_done_t& msg);

  /// `member` was lost while the set was written (the arbiter no longer
  /// waits for it): the set goes on without its part. True when it was
  /// still awaited.
  bool MemberLost(int member);

  const run_checkpoint_t& request() const { return request_; }
  const std::vector<int>& members() const { return members_; }
  /// The files written, relative to the run folder's resume/ (when the
  /// writer keeps the run folder), in members() order, then the arbiter's.
  std::vector<std::string> Files() const;
  /// Why the set failed, naming who.
  const std::string& failure() const { return failure_; }

 private:
  run_checkpoint_t request_;
  std::vector<int> members_;
  int64_t started_us_;
  int64_t resend_us_;
  int64_t timeout_us_;
  int64_t last_sent_us_;
  std::map<int, std::string> member_files_;
  std::string arbiter_file_;
  bool arbiter_done_ = false;
  std::string failure_;
};

}  // namespace hbf
