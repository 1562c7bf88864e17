#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>

namespace hbf {

/// `ready_t.role` of a claim: a learner that joined a run asks whether its
/// member id is free before it opens any file (docs/protocol.md). Not a
/// ready message: hbf-sim counts only roles 1 and 2.
constexpr int8_t kRoleClaim = 3;

/// Who a learner process is: `ready_t.host` and `ready_t.pid`.
struct ProcessIdentity {
  std::string host;
  int32_t pid = 0;

  bool operator==(const ProcessIdentity& o) const {
    return pid == o.pid && host == o.host;
  }
  bool operator!=(const ProcessIdentity& o) const { return !(*this == o); }
  bool operator<(const ProcessIdentity& o) const {
    return host != o.host ? host < o.host : pid < o.pid;
  }
  /// "pid 123 on host h1".
  std::string Describe() const;
};

/// A learner's rule for taking its member id (docs/architecture.md,
/// "Liveness"): one member id, one process, so that two processes never
/// write one learner_NN.csv or one checkpoint.
///
/// * After joining the run and before it opens a file, the learner claims
///   its id for `window_us`: it publishes a claim (ready_t, role
///   kRoleClaim, its host and pid) every `repeat_us` and listens.
/// * The id is taken when, during the claim, it hears a ready message for
///   its id from another process, a heartbeat on its id's channel (its own
///   start only after the claim), or the claim of another process whose
///   (host, pid) is smaller (of two claiming at once, the smaller keeps
///   it). The learner then refuses to run. A heartbeat does not say who
///   sent it, and it often comes before the holder's answer to the first
///   claim: after one, the verdict waits up to `identify_us` for a ready
///   message that names the holder.
/// * Otherwise it holds the id. A holder answers every claim of another
///   process for its id with its own ready message (at most once per
///   `repeat_us`), so that the claimant learns who holds it.
///
/// Pure: messages and the time (monotonic microseconds) in, what to send
/// out.
class MemberClaim {
 public:
  struct Rules {
    int64_t window_us = 1'000'000;
    int64_t repeat_us = 250'000;
    int64_t identify_us = 500'000;
  };
  enum class Verdict { kClaiming, kAlone, kTaken };

  MemberClaim(int member, ProcessIdentity self, int64_t start_us);
  MemberClaim(int member, ProcessIdentity self, int64_t start_us, Rules rules);

  /// While claiming: publish a claim now.
  bool ClaimDue(int64_t now_us);
  /// A ready_t (any role) heard for `member` from `from`.
  void OnReady(int8_t role, int member, const ProcessIdentity& from,
               int64_t now_us);
  /// A heartbeat of this run on `member`'s status channel.
  void OnHeartbeat(int member, int64_t now_us);
  /// kAlone once the window passed without a sign of another process
  /// (from then on it holds the id); kTaken as soon as another process was
  /// named, or `identify_us` after a heartbeat that named nobody.
  Verdict Check(int64_t now_us);

  /// Who holds the id (after kTaken): "pid 123 on host h1", or "another
  /// process" when only its heartbeats were heard.
  const std::string& taken_by() const { return taken_by_; }

  /// While holding: answer a message just passed to OnReady with this
  /// learner's ready message.
  bool AnswerDue() {
    const bool due = answer_due_;
    answer_due_ = false;
    return due;
  }
  /// The process whose claim was last answered.
  const ProcessIdentity& claimant() const { return claimant_; }

 private:
  int member_;
  ProcessIdentity self_;
  Rules rules_;
  int64_t start_us_;
  Verdict verdict_ = Verdict::kClaiming;
  bool claimed_ = false;
  bool heartbeat_heard_ = false;
  int64_t heartbeat_us_ = 0;
  int64_t last_claim_us_ = 0;
  std::string taken_by_;
  bool answer_due_ = false;
  bool answered_ = false;
  int64_t last_answer_us_ = 0;
  ProcessIdentity claimant_;
};

/// The arbiter's view of the member ids claimed (docs/protocol.md): a
/// claim for a member answered by the ready message of another process, or
/// two processes claiming one id at once, is a duplicate member. Each pair
/// is reported once. Pure.
class DuplicateMembers {
 public:
  struct Duplicate {
    int member = -1;
    ProcessIdentity holder;   // keeps the id
    ProcessIdentity refused;  // was refused
  };

  /// How long after a claim an answer or a second claim counts.
  explicit DuplicateMembers(int64_t window_us = 3'000'000)
      : window_us_(window_us) {}

  /// A ready_t of role 1 (learner) or kRoleClaim; a new duplicate, if any.
  std::optional<Duplicate> OnReady(int8_t role, int member,
                                   const ProcessIdentity& from, int64_t now_us);
  int64_t count() const { return static_cast<int64_t>(reported_.size()); }

 private:
  std::optional<Duplicate> Report(int member, const ProcessIdentity& holder,
                                  const ProcessIdentity& refused);

  int64_t window_us_;
  // Per member, the latest claim: who and when.
  std::map<int, std::pair<ProcessIdentity, int64_t>> claims_;
  std::set<std::pair<int, ProcessIdentity>> reported_;  // (member, refused)
};

}  // namespace hbf
