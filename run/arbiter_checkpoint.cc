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
  for (const std::vector<char>* v :
       {&s.learning_took_part, &s.test_took_part}) {
    out.U64(v->size());
    for (char x : *v) out.U8(x != 0 ? 1 : 0);
  }
  const ArbiterTotals& t = s.totals;
  for (int64_t x : {t.steps_decided, t.missing, t.invalid, t.safe_actions,
                    t.learning_steps}) {
    out.I64(x);
  }
  for (const std::vector<int64_t>* v : {&t.active_steps, &t.late}) {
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
  for (std::vector<char>* v : {&s.learning_took_part, &s.test_took_part}) {
    if (in.U64() != static_cast<uint64_t>(num_members)) {
      in.Fail("flags for another number of members");
    }
    for (int m = 0; m < num_members; ++m) v->push_back(in.U8() != 0);
  }
  ArbiterTotals& t = s.totals;
  for (int64_t* x : {&t.steps_decided, &t.missing, &t.invalid, &t.safe_actions,
                     &t.learning_steps}) {
    *x = in.I64();
  }
  for (std::vector<int64_t>* v : {&t.active_steps, &t.late}) {
    if (in.U64() != static_cast<uint64_t>(num_members)) {
      in.Fail("counters for another number of members");
    }
    for (int m = 0; m < num_members; ++m) v->push_back(in.I64());
  }
  if (!in.AtEnd()) in.Fail("unexpected bytes after the state");
  return s;
}

}  // namespace hbf
