#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "common/random.h"

namespace hbf {

class DdpgAgent;

/// Version of the checkpoint format written by SaveCheckpoint.
inline constexpr uint32_t kCheckpointVersion = 1;

/// CRC-32 (IEEE 802.3, as zlib computes it) of `size` bytes.
uint32_t Crc32(const void* data, size_t size);

/// Appends little-endian binary values to a byte string.
class CheckpointWriter {
 public:
  void U8(uint8_t x) { bytes_.push_back(static_cast<char>(x)); }
  void U32(uint32_t x);
  void U64(uint64_t x);
  void I64(int64_t x) { U64(static_cast<uint64_t>(x)); }
  void F64(double x);
  void String(const std::string& s);
  /// A length-prefixed float array.
  void Floats(const float* data, size_t count);
  void Vector(const Eigen::VectorXf& v) {
    Floats(v.data(), static_cast<size_t>(v.size()));
  }
  void VectorD(const Eigen::VectorXd& v);
  void RngState(const Rng& rng);
  const std::string& bytes() const { return bytes_; }
  std::string& mutable_bytes() { return bytes_; }

 private:
  std::string bytes_;
};

/// Reads what CheckpointWriter wrote. Every read past the end throws
/// std::runtime_error naming `origin` ("truncated").
class CheckpointReader {
 public:
  CheckpointReader(const std::string& bytes, size_t begin, size_t end,
                   std::string origin);
  uint8_t U8();
  uint32_t U32();
  uint64_t U64();
  int64_t I64() { return static_cast<int64_t>(U64()); }
  double F64();
  std::string String();
  /// A length-prefixed float array of exactly `count` floats into `data`.
  void Floats(float* data, size_t count, const char* what);
  void Vector(Eigen::VectorXf* v, const char* what) {
    Floats(v->data(), static_cast<size_t>(v->size()), what);
  }
  void VectorD(Eigen::VectorXd* v, const char* what);
  void RngState(Rng* rng);
  bool AtEnd() const { return pos_ == end_; }
  /// Throws the reader's std::runtime_error with `what`.
  [[noreturn]] void Fail(const std::string& what) const;

 private:
  void Need(size_t n);
  const std::string& bytes_;
  size_t pos_;
  size_t end_;
  std::string origin_;
};

/// The identity of a learner's shapes and configuration: every config key
/// with its value, the observation width and the action bounds, as text.
/// A checkpoint loads only into an agent with the same fingerprint.
std::string AgentFingerprint(const DdpgAgent& agent);

/// Writes the agent's whole learning state (networks, targets, Adam state,
/// counters, RNG states, noise state, and with `include_replay` the replay
/// memory) to `path`, atomically (temporary file in the same folder,
/// fsync, rename). Layout, all little-endian:
///   8 bytes magic "HBFDDPG\0", u32 version, u32 flags (bit 0: replay),
///   string fingerprint (u64 length + bytes), payload (DdpgAgent::WriteState),
///   u32 CRC-32 of everything before it.
/// Throws std::runtime_error when the file cannot be written.
void SaveCheckpoint(const DdpgAgent& agent, const std::string& path,
                    bool include_replay);

/// Restores a checkpoint written by SaveCheckpoint into `agent`, which must
/// have been built with the same config, observation width and bounds. A
/// missing, truncated, corrupted (checksum), foreign (magic), newer
/// (version) or mismatched (fingerprint: the message names the keys that
/// differ) file is refused with std::runtime_error before the agent is
/// touched. The learning flag is not part of a checkpoint: set it after
/// loading. Without a saved replay memory the agent's memory is emptied.
void LoadCheckpoint(const std::string& path, DdpgAgent* agent);

}  // namespace hbf
