// Fuzz target checkpoint: LoadCheckpoint() (learner/checkpoint.h) into a
// small agent. Input: one mode byte, then either the whole file (even mode)
// or, so that the fuzzer gets past the magic, version, fingerprint and
// checksum, the payload alone (odd mode), which the target wraps in a valid
// header for this agent and a correct CRC-32.
//
// Checked: a bad file is refused with std::runtime_error (the documented
// error) and leaves the agent as it was; any other exception, a crash or a
// sanitizer report is a finding.
#include <Eigen/Core>
#include <cstring>
#include <stdexcept>
#include <string>

#include "learner/checkpoint.h"
#include "learner/ddpg_agent.h"
#include "tests/fuzz/fuzz_target.h"

namespace hbf {
namespace {

DdpgConfig Small() {
  DdpgConfig c;
  c.layer1 = 4;
  c.layer2 = 3;
  c.observation_steps = 5;
  c.memory_size = 20;
  c.batch_size = 4;
  c.replay_steps = 4;
  c.noise = NoiseKind::kOu;
  return c;
}

DdpgAgent* Agent() {
  static DdpgAgent* agent =
      new DdpgAgent(Small(), 3, Eigen::VectorXd::Constant(2, -1.0),
                    Eigen::VectorXd::Constant(2, 1.0), 1, 2);
  return agent;
}

std::string Wrapped(const uint8_t* payload, size_t size) {
  CheckpointWriter out;
  out.mutable_bytes().append("HBFDDPG", 8);  // the magic, NUL included
  out.U32(kCheckpointVersion);
  out.U32(1);
  out.String(AgentFingerprint(*Agent()));
  out.mutable_bytes().append(reinterpret_cast<const char*>(payload), size);
  out.U32(Crc32(out.bytes().data(), out.bytes().size()));
  return out.bytes();
}

}  // namespace
}  // namespace hbf

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1 || size > (1 << 20)) return 0;
  std::string file;
  if (data[0] % 2 == 1) {
    file = hbf::Wrapped(data + 1, size - 1);
  } else {
    file.assign(reinterpret_cast<const char*>(data + 1), size - 1);
  }
  const std::string path = hbf::fuzz::InputFile(
      reinterpret_cast<const uint8_t*>(file.data()), file.size(), ".ckpt");
  hbf::DdpgAgent* agent = hbf::Agent();
  // Bit for bit: an accepted payload may have loaded NaN weights, and NaN
  // compares unequal to itself.
  const Eigen::VectorXf before = agent->ddpg().actor().params();
  try {
    hbf::LoadCheckpoint(path, agent);
  } catch (const std::runtime_error&) {
    const Eigen::VectorXf& after = agent->ddpg().actor().params();
    if (after.size() != before.size() ||
        std::memcmp(after.data(), before.data(),
                    sizeof(float) * static_cast<size_t>(before.size())) != 0) {
      hbf::fuzz::Finding("a refused checkpoint changed the agent");
    }
  }
  return 0;
}
