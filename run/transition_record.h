#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace hbf {

/// One learning transition as hbf-sim published it: the float32 wire
/// values of step_t (docs/protocol.md), the reward as its double.
struct RecordedTransition {
  std::vector<float> observation;       // s, encoded
  std::vector<float> action;            // a, action units
  double reward = 0;                    // r
  std::vector<float> next_observation;  // s', encoded
  bool absorbing = false;
};

/// The run's shared replay record, `<run>/resume/transitions.bin`: every
/// learning transition hbf-sim published, once for the whole ensemble. The
/// members store exactly these transitions, so on resume each rebuilds its
/// replay memory from the record instead of every member's checkpoint
/// holding a copy (docs/resume.md). Layout, little-endian:
///   8 bytes magic "HBFTREC\0", u32 version, u32 observation width,
///   u32 action width, u32 0, i64 run id; then fixed-size records:
///   f32 s[obs], f32 a[act], f64 r, f32 s'[obs], u8 absorbing.
/// A record cut off by a crash is never counted.
inline constexpr uint32_t kTransitionRecordVersion = 1;

/// Appends to the record. Writes are buffered; Flush() puts everything
/// appended so far on disk (fsync), which a checkpoint set does before it
/// counts on the record.
class TransitionRecordWriter {
 public:
  /// A new record at `path` (an existing file is replaced), or with
  /// `keep` >= 0 an existing one, cut back to its first `keep` records:
  /// its header must match, and it must hold at least `keep` whole records.
  /// Throws std::runtime_error naming the file and what is wrong.
  TransitionRecordWriter(const std::string& path, int64_t run_id,
                         int observation_dim, int action_dim,
                         int64_t keep = -1);
  ~TransitionRecordWriter();
  TransitionRecordWriter(const TransitionRecordWriter&) = delete;
  TransitionRecordWriter& operator=(const TransitionRecordWriter&) = delete;

  /// Appends one transition; widths as given at construction.
  void Append(const float* observation, const float* action, double reward,
              const float* next_observation, bool absorbing);
  /// Writes the buffer and fsyncs; throws std::runtime_error on failure.
  void Flush();
  /// Records appended, including those still buffered.
  int64_t count() const { return count_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int obs_dim_;
  int action_dim_;
  size_t record_bytes_;
  int fd_ = -1;
  int64_t count_ = 0;
  std::string buffer_;
};

/// Reads the first `count` records of the record at `path`, checking its
/// header against `run_id` and the widths, and calls `visit` for each in
/// order. Throws std::runtime_error naming the file when it is missing,
/// foreign, of other widths or shorter than `count` records.
void ReadTransitionRecord(
    const std::string& path, int64_t run_id, int observation_dim,
    int action_dim, int64_t count,
    const std::function<void(const RecordedTransition&)>& visit);

/// Bytes of one record of the given widths.
size_t TransitionRecordBytes(int observation_dim, int action_dim);

}  // namespace hbf
