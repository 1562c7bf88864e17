#include "learner/checkpoint.h"

#include <array>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "common/files.h"
#include "learner/ddpg_agent.h"

namespace hbf {
namespace {

constexpr char kMagic[8] = {'H', 'B', 'F', 'D', 'D', 'P', 'G', '\0'};
constexpr uint32_t kFlagReplay = 1;

bool HostIsLittleEndian() {
  const uint32_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

std::array<uint32_t, 256> MakeCrcTable() {
  std::array<uint32_t, 256> table{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}

// Parses "key=value" lines into pairs, in order.
std::vector<std::pair<std::string, std::string>> Lines(const std::string& s) {
  std::vector<std::pair<std::string, std::string>> out;
  std::istringstream in(s);
  std::string line;
  while (std::getline(in, line)) {
    const size_t eq = line.find('=');
    if (eq == std::string::npos) {
      out.emplace_back(line, "");
    } else {
      out.emplace_back(line.substr(0, eq), line.substr(eq + 1));
    }
  }
  return out;
}

std::string DescribeMismatch(const std::string& file, const std::string& mine) {
  const auto a = Lines(file);
  const auto b = Lines(mine);
  std::string diff;
  for (const auto& [key, value] : b) {
    std::string theirs = "(absent)";
    for (const auto& [k2, v2] : a) {
      if (k2 == key) theirs = v2;
    }
    if (theirs != value) {
      diff +=
          "\n  " + key + ": checkpoint " + theirs + ", this learner " + value;
    }
  }
  if (diff.empty()) diff = "\n  (fingerprints differ in layout)";
  return diff;
}

}  // namespace

uint32_t Crc32(const void* data, size_t size) {
  static const std::array<uint32_t, 256> kTable = MakeCrcTable();
  const auto* p = static_cast<const unsigned char*>(data);
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) c = kTable[(c ^ p[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

void CheckpointWriter::U32(uint32_t x) {
  for (int i = 0; i < 4; ++i) U8(static_cast<uint8_t>(x >> (8 * i)));
}

void CheckpointWriter::U64(uint64_t x) {
  for (int i = 0; i < 8; ++i) U8(static_cast<uint8_t>(x >> (8 * i)));
}

void CheckpointWriter::F64(double x) {
  uint64_t bits;
  std::memcpy(&bits, &x, sizeof(bits));
  U64(bits);
}

void CheckpointWriter::String(const std::string& s) {
  U64(s.size());
  bytes_.append(s);
}

void CheckpointWriter::Floats(const float* data, size_t count) {
  U64(count);
  if (HostIsLittleEndian()) {
    bytes_.append(reinterpret_cast<const char*>(data), count * sizeof(float));
  } else {
    for (size_t i = 0; i < count; ++i) {
      uint32_t bits;
      std::memcpy(&bits, data + i, sizeof(bits));
      U32(bits);
    }
  }
}

void CheckpointWriter::VectorD(const Eigen::VectorXd& v) {
  U64(static_cast<uint64_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) F64(v[i]);
}

void CheckpointWriter::RngState(const Rng& rng) {
  const Rng::FullState s = rng.GetState();
  for (uint64_t w : s.words) U64(w);
  U8(s.has_spare_normal ? 1 : 0);
  F64(s.spare_normal);
}

CheckpointReader::CheckpointReader(const std::string& bytes, size_t begin,
                                   size_t end, std::string origin)
    : bytes_(bytes), pos_(begin), end_(end), origin_(std::move(origin)) {}

void CheckpointReader::Fail(const std::string& what) const {
  throw std::runtime_error("checkpoint '" + origin_ + "' refused: " + what);
}

void CheckpointReader::Need(size_t n) {
  if (end_ - pos_ < n) Fail("truncated (needs more bytes than it holds)");
}

uint8_t CheckpointReader::U8() {
  Need(1);
  return static_cast<uint8_t>(bytes_[pos_++]);
}

uint32_t CheckpointReader::U32() {
  Need(4);
  uint32_t x = 0;
  for (int i = 0; i < 4; ++i) {
    x |= static_cast<uint32_t>(static_cast<unsigned char>(bytes_[pos_++]))
         << (8 * i);
  }
  return x;
}

uint64_t CheckpointReader::U64() {
  Need(8);
  uint64_t x = 0;
  for (int i = 0; i < 8; ++i) {
    x |= static_cast<uint64_t>(static_cast<unsigned char>(bytes_[pos_++]))
         << (8 * i);
  }
  return x;
}

double CheckpointReader::F64() {
  const uint64_t bits = U64();
  double x;
  std::memcpy(&x, &bits, sizeof(x));
  return x;
}

std::string CheckpointReader::String() {
  const uint64_t n = U64();
  Need(n);
  std::string s = bytes_.substr(pos_, n);
  pos_ += n;
  return s;
}

void CheckpointReader::Floats(float* data, size_t count, const char* what) {
  const uint64_t n = U64();
  if (n != count) {
    Fail(std::string(what) + " has " + std::to_string(n) +
         " values, expected " + std::to_string(count));
  }
  Need(count * sizeof(float));
  if (HostIsLittleEndian()) {
    std::memcpy(data, bytes_.data() + pos_, count * sizeof(float));
    pos_ += count * sizeof(float);
  } else {
    for (size_t i = 0; i < count; ++i) {
      const uint32_t bits = U32();
      std::memcpy(data + i, &bits, sizeof(bits));
    }
  }
}

void CheckpointReader::VectorD(Eigen::VectorXd* v, const char* what) {
  const uint64_t n = U64();
  if (n != static_cast<uint64_t>(v->size())) {
    Fail(std::string(what) + " has the wrong size");
  }
  for (Eigen::Index i = 0; i < v->size(); ++i) (*v)[i] = F64();
}

void CheckpointReader::RngState(Rng* rng) {
  Rng::FullState s;
  for (auto& w : s.words) w = U64();
  s.has_spare_normal = U8() != 0;
  s.spare_normal = F64();
  rng->SetState(s);
}

std::string AgentFingerprint(const DdpgAgent& agent) {
  std::string text;
  for (const auto& [key, value] : DdpgConfigEntries(agent.config())) {
    // How the targets were first initialised does not matter once a
    // checkpoint replaces them, so it does not tie a file to an agent.
    if (key == "grl_target_init") continue;
    text += key + "=" + value + "\n";
  }
  text += "obs_dim=" + std::to_string(agent.obs_dim()) + "\n";
  text += "action_dim=" + std::to_string(agent.action_dim()) + "\n";
  for (int i = 0; i < agent.action_dim(); ++i) {
    text += "action_min[" + std::to_string(i) +
            "]=" + FormatExact(agent.action_min()[i]) + "\n";
    text += "action_max[" + std::to_string(i) +
            "]=" + FormatExact(agent.action_max()[i]) + "\n";
  }
  return text;
}

void SaveCheckpoint(const DdpgAgent& agent, const std::string& path,
                    bool include_replay) {
  CheckpointWriter out;
  out.mutable_bytes().append(kMagic, sizeof(kMagic));
  out.U32(kCheckpointVersion);
  out.U32(include_replay ? kFlagReplay : 0);
  out.String(AgentFingerprint(agent));
  agent.WriteState(&out, include_replay);
  out.U32(Crc32(out.bytes().data(), out.bytes().size()));
  WriteFileAtomically(path, out.bytes());
}

void LoadCheckpoint(const std::string& path, DdpgAgent* agent) {
  std::string bytes;
  try {
    bytes = ReadFile(path);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("checkpoint '" + path +
                             "' refused: " + std::string(e.what()));
  }
  CheckpointReader header(bytes, 0, bytes.size(), path);
  if (bytes.size() < sizeof(kMagic) + 4 + 4 + 8 + 4 ||
      std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    header.Fail("not an hbf DDPG checkpoint (bad magic or too short)");
  }
  const size_t body_end = bytes.size() - 4;
  CheckpointReader trailer(bytes, body_end, bytes.size(), path);
  const uint32_t stored_crc = trailer.U32();
  CheckpointReader in(bytes, sizeof(kMagic), body_end, path);
  const uint32_t version = in.U32();
  if (version != kCheckpointVersion) {
    in.Fail("format version " + std::to_string(version) +
            ", this build reads version " + std::to_string(kCheckpointVersion));
  }
  if (Crc32(bytes.data(), body_end) != stored_crc) {
    in.Fail("checksum mismatch (the file is corrupted or truncated)");
  }
  in.U32();  // flags; the payload says again whether the replay is there
  const std::string fingerprint = in.String();
  const std::string mine = AgentFingerprint(*agent);
  if (fingerprint != mine) {
    in.Fail("written for a different learner configuration or shape:" +
            DescribeMismatch(fingerprint, mine));
  }
  // Read into a fresh agent so that a bad payload leaves `agent` untouched.
  DdpgAgent scratch(agent->config(), agent->obs_dim(), agent->action_min(),
                    agent->action_max(), 0, 0);
  scratch.ReadState(&in);
  scratch.set_learning(agent->learning());
  *agent = std::move(scratch);
}

}  // namespace hbf
