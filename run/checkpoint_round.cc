#include "run/checkpoint_round.h"

#include <algorithm>

#include "common/files.h"

namespace hbf {

CheckpointRound::CheckpointRound(const run_checkpoint_t& request,
                                 std::vector<int> members, int64_t now_us,
                                 int64_t resend_us, int64_t timeout_us)
    : request_(request),
      members_(std::move(members)),
      started_us_(now_us),
      resend_us_(resend_us),
      timeout_us_(timeout_us),
      last_sent_us_(now_us) {}

void CheckpointRound::OnDone(const checkpoint_done_t& msg) {
  if (msg.run_id != request_.run_id || msg.set != request_.set) return;
  const std::string who = msg.role == checkpoint_done_t::ROLE_ARBITER
                              ? std::string("the arbiter")
                              : "member " + std::to_string(msg.member);
  if (!msg.error.empty()) {
    if (failure_.empty()) failure_ = who + ": " + msg.error;
    return;
  }
  if (msg.role == checkpoint_done_t::ROLE_ARBITER) {
    arbiter_done_ = true;
    arbiter_file_ = msg.file;
  } else if (msg.role == checkpoint_done_t::ROLE_LEARNER &&
             std::find(members_.begin(), members_.end(), msg.member) !=
                 members_.end()) {
    member_files_[msg.member] = msg.file;
  }
}

bool CheckpointRound::MemberLost(int member) {
  const auto it = std::find(members_.begin(), members_.end(), member);
  if (it == members_.end() || member_files_.count(member) != 0) return false;
  members_.erase(it);
  return true;
}

CheckpointRound::Wait CheckpointRound::Poll(int64_t now_us) {
  if (!failure_.empty()) return Wait::kFailed;
  if (arbiter_done_ && member_files_.size() == members_.size()) {
    return Wait::kDone;
  }
  if (now_us - started_us_ > timeout_us_) {
    std::string missing;
    if (!arbiter_done_) missing = "the arbiter";
    for (int m : members_) {
      if (member_files_.count(m) != 0) continue;
      missing +=
          (missing.empty() ? "member " : ", member ") + std::to_string(m);
    }
    failure_ = "no answer from " + missing + " within " +
               FormatShort(timeout_us_ * 1e-6) + " s";
    return Wait::kFailed;
  }
  if (now_us - last_sent_us_ >= resend_us_) {
    last_sent_us_ = now_us;
    return Wait::kResend;
  }
  return Wait::kWaiting;
}

std::vector<std::string> CheckpointRound::Files() const {
  std::vector<std::string> files;
  for (int m : members_) {
    const auto it = member_files_.find(m);
    if (it != member_files_.end()) files.push_back(it->second);
  }
  if (arbiter_done_) files.push_back(arbiter_file_);
  return files;
}

}  // namespace hbf
