#include "run/sim_checkpoint.h"

#include <cmath>
#include <stdexcept>

#include "common/files.h"
#include "learner/checkpoint.h"
#include "run/resume_set.h"

namespace hbf {

namespace {

constexpr char kMagic[9] = "HBFSIMST";

}  // namespace

std::string EncodeSimCheckpoint(const SimCheckpoint& s) {
  CheckpointWriter out;
  out.I64(s.run_id);
  out.I64(s.set);
  out.I64(s.next_step);
  out.I64(s.transitions);
  out.I64(s.tally.learning_steps);
  out.I64(s.tally.learning_episodes);
  out.I64(s.tally.episodes);
  out.U64(s.tally.test_returns.size());
  for (double r : s.tally.test_returns) out.F64(r);
  Rng rng;
  rng.SetState(s.env_rng);
  out.RngState(rng);
  out.F64(s.wall_s);
  const DecisionTotals& d = s.decisions;
  out.I64(d.safe_actions);
  out.I64(d.missing_member_steps);
  out.I64(d.learning_steps);
  out.U64(d.active_count.size());
  for (int64_t c : d.active_count) out.I64(c);
  out.I64(s.resumes);
  return FrameStateFile(kMagic, out.bytes());
}

SimCheckpoint ReadSimCheckpoint(const std::string& path) {
  const std::string payload = ReadStateFile(path, kMagic);
  CheckpointReader in(payload, 0, payload.size(), path);
  SimCheckpoint s;
  s.run_id = in.I64();
  s.set = in.I64();
  s.next_step = in.I64();
  s.transitions = in.I64();
  s.tally.learning_steps = in.I64();
  s.tally.learning_episodes = in.I64();
  s.tally.episodes = in.I64();
  const uint64_t tests = in.U64();
  if (tests > static_cast<uint64_t>(std::max<int64_t>(0, s.tally.episodes))) {
    in.Fail("more test returns than episodes");
  }
  for (uint64_t i = 0; i < tests; ++i) s.tally.test_returns.push_back(in.F64());
  Rng rng;
  in.RngState(&rng);
  s.env_rng = rng.GetState();
  s.wall_s = in.F64();
  DecisionTotals& d = s.decisions;
  d.safe_actions = in.I64();
  d.missing_member_steps = in.I64();
  d.learning_steps = in.I64();
  const uint64_t members = in.U64();
  if (members > 64) in.Fail("more than 64 members");
  for (uint64_t i = 0; i < members; ++i) d.active_count.push_back(in.I64());
  s.resumes = in.I64();
  if (!in.AtEnd()) in.Fail("unexpected bytes after the state");
  if (s.set < 0 || s.next_step < 0 || s.transitions < 0 ||
      s.tally.episodes != s.set || !std::isfinite(s.wall_s)) {
    in.Fail("inconsistent counters");
  }
  return s;
}

}  // namespace hbf
