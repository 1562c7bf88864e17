#include "run/arbiter_checkpoint.h"

#include <stdexcept>

#include "learner/checkpoint.h"
#include "run/resume_set.h"

namespace hbf {

namespace {

constexpr char kMagic[9] = "HBFARBST";

}  // namespace

std::string EncodeArbiterCheckpoint(const ArbiterCheckpoint& s) {
  CheckpointWriter out;
  out.I64(s.run_id);
  out.I64(s.set);
  out.I64(s.next_step);
  out.VectorD(s.learning_average);
  out.VectorD(s.test_average);
  out.I64(s.steps_decided);
  out.I64(s.missing);
  out.I64(s.invalid);
  out.I64(s.safe_actions);
  out.I64(s.run_learning_steps);
  for (const std::vector<int64_t>* v : {&s.run_active_steps, &s.late}) {
    out.U64(v->size());
    for (int64_t x : *v) out.I64(x);
  }
  return FrameStateFile(kMagic, out.bytes());
}

ArbiterCheckpoint ReadArbiterCheckpoint(const std::string& path,
                                        int num_members) {
  const std::string payload = ReadStateFile(path, kMagic);
  CheckpointReader in(payload, 0, payload.size(), path);
  ArbiterCheckpoint s;
  s.run_id = in.I64();
  s.set = in.I64();
  s.next_step = in.I64();
  s.learning_average.resize(num_members);
  s.test_average.resize(num_members);
  in.VectorD(&s.learning_average, "learning history");
  in.VectorD(&s.test_average, "test history");
  s.steps_decided = in.I64();
  s.missing = in.I64();
  s.invalid = in.I64();
  s.safe_actions = in.I64();
  s.run_learning_steps = in.I64();
  for (std::vector<int64_t>* v : {&s.run_active_steps, &s.late}) {
    if (in.U64() != static_cast<uint64_t>(num_members)) {
      in.Fail("counters for another number of members");
    }
    for (int m = 0; m < num_members; ++m) v->push_back(in.I64());
  }
  if (!in.AtEnd()) in.Fail("unexpected bytes after the state");
  return s;
}

}  // namespace hbf
