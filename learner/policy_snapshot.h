#pragma once

#include <atomic>
#include <cstdint>

#include <Eigen/Core>

namespace hbf {

/// The actor weights that a real-time learner acts with, handed from its
/// training thread to its acting thread (docs/real-time.md, "Learners"). A
/// triple buffer: the writer fills a buffer of its own and swaps it in
/// whole, the reader takes the newest whole one; neither ever waits for the
/// other, and the reader never sees a half-updated network. After
/// construction nothing allocates.
///
/// One writer thread and one reader thread.
class PolicySnapshot {
 public:
  explicit PolicySnapshot(const Eigen::VectorXf& initial)
      : buffers_{initial, initial, initial} {}

  /// Writer: publishes a copy of `params` (the same size as the initial
  /// weights).
  void Publish(const Eigen::VectorXf& params) {
    buffers_[back_] = params;
    const int old = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    back_ = old & kIndexMask;
    published_.fetch_add(1, std::memory_order_relaxed);
  }

  /// Reader: the newest published weights. The reference stays valid and
  /// unchanged until the reader's next call.
  const Eigen::VectorXf& Latest() {
    if (middle_.load(std::memory_order_acquire) & kFresh) {
      const int old = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = old & kIndexMask;
      taken_++;
    }
    return buffers_[front_];
  }

  /// Snapshots published so far (writer's count, any thread).
  int64_t published() const {
    return published_.load(std::memory_order_relaxed);
  }
  /// Fresh snapshots the reader took (reader's thread only).
  int64_t taken() const { return taken_; }

 private:
  static constexpr int kIndexMask = 3;
  static constexpr int kFresh = 4;

  Eigen::VectorXf buffers_[3];
  int back_ = 0;                // the writer's buffer
  std::atomic<int> middle_{1};  // the handed-over buffer, | kFresh when new
  int front_ = 2;               // the reader's buffer
  std::atomic<int64_t> published_{0};
  int64_t taken_ = 0;
};

}  // namespace hbf
