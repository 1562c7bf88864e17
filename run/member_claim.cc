#include "run/member_claim.h"

namespace hbf {

namespace {
constexpr int8_t kRoleLearner = 1;  // ready_t::ROLE_LEARNER
}  // namespace

std::string ProcessIdentity::Describe() const {
  return "pid " + std::to_string(pid) + " on host " + host;
}

MemberClaim::MemberClaim(int member, ProcessIdentity self, int64_t start_us)
    : MemberClaim(member, std::move(self), start_us, Rules{}) {}

MemberClaim::MemberClaim(int member, ProcessIdentity self, int64_t start_us,
                         Rules rules)
    : member_(member),
      self_(std::move(self)),
      rules_(rules),
      start_us_(start_us) {}

bool MemberClaim::ClaimDue(int64_t now_us) {
  if (verdict_ != Verdict::kClaiming) return false;
  if (claimed_ && now_us - last_claim_us_ < rules_.repeat_us) return false;
  claimed_ = true;
  last_claim_us_ = now_us;
  return true;
}

void MemberClaim::OnReady(int8_t role, int member, const ProcessIdentity& from,
                          int64_t now_us) {
  if (member != member_ || from == self_) return;  // not ours, or our echo
  if (role != kRoleLearner && role != kRoleClaim) return;
  if (verdict_ == Verdict::kClaiming) {
    // A ready: the other holds the id. A claim: of two claiming at once,
    // the smaller identity keeps it.
    if (role == kRoleLearner || from < self_) {
      verdict_ = Verdict::kTaken;
      taken_by_ = from.Describe();
    }
    return;
  }
  if (verdict_ != Verdict::kAlone || role != kRoleClaim) return;
  // Holding: tell the claimant, at most once per repeat period.
  if (answered_ && now_us - last_answer_us_ < rules_.repeat_us) return;
  answered_ = true;
  last_answer_us_ = now_us;
  answer_due_ = true;
  claimant_ = from;
}

void MemberClaim::OnHeartbeat(int member, int64_t now_us) {
  // Our own heartbeats start only once we hold the id.
  if (member != member_ || verdict_ != Verdict::kClaiming) return;
  if (heartbeat_heard_) return;
  heartbeat_heard_ = true;
  heartbeat_us_ = now_us;
}

MemberClaim::Verdict MemberClaim::Check(int64_t now_us) {
  if (verdict_ != Verdict::kClaiming) return verdict_;
  if (heartbeat_heard_) {
    // Taken; wait a little for the holder's answer to say who it is.
    if (now_us - heartbeat_us_ >= rules_.identify_us) {
      verdict_ = Verdict::kTaken;
      taken_by_ = "another process";
    }
  } else if (claimed_ && now_us - start_us_ >= rules_.window_us) {
    verdict_ = Verdict::kAlone;
  }
  return verdict_;
}

std::optional<DuplicateMembers::Duplicate> DuplicateMembers::OnReady(
    int8_t role, int member, const ProcessIdentity& from, int64_t now_us) {
  auto it = claims_.find(member);
  const bool recent = it != claims_.end() &&
                      now_us - it->second.second <= window_us_ &&
                      it->second.first != from;
  if (role == kRoleClaim) {
    std::optional<Duplicate> found;
    // Two claiming at once: the smaller keeps the id.
    if (recent) {
      const ProcessIdentity& other = it->second.first;
      found = other < from ? Report(member, other, from)
                           : Report(member, from, other);
    }
    claims_[member] = {from, now_us};
    return found;
  }
  if (role != kRoleLearner || !recent) return std::nullopt;
  // A claim answered by the ready message of another process.
  return Report(member, from, it->second.first);
}

std::optional<DuplicateMembers::Duplicate> DuplicateMembers::Report(
    int member, const ProcessIdentity& holder, const ProcessIdentity& refused) {
  if (!reported_.insert({member, refused}).second) return std::nullopt;
  return Duplicate{member, holder, refused};
}

}  // namespace hbf
