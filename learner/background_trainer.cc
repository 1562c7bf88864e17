#include "learner/background_trainer.h"

#include <pthread.h>

#include <chrono>
#include <utility>

#include "common/check.h"
#include "common/thread_priority.h"

namespace hbf {

BackgroundTrainer::BackgroundTrainer(DdpgAgent* agent, PolicySnapshot* snapshot,
                                     int64_t max_owed_updates,
                                     bool background_priority)
    : agent_(agent), snapshot_(snapshot), max_owed_updates_(max_owed_updates) {
  HBF_CHECK(agent_ != nullptr && snapshot_ != nullptr &&
            max_owed_updates_ >= 1);
  PublishReport(0);
  thread_ =
      std::thread([this, background_priority] { Loop(background_priority); });
  // Until the thread has its priority, report() would not say what it got.
  std::unique_lock<PiMutex> lock(report_mutex_);
  started_.wait(lock, [this] { return !priority_.empty(); });
}

BackgroundTrainer::~BackgroundTrainer() { Stop(); }

void BackgroundTrainer::Add(Transition transition) {
  {
    std::lock_guard<PiMutex> lock(queue_mutex_);
    queue_.push_back(std::move(transition));
    idle_now_ = false;
  }
  wake_.notify_one();
}

void BackgroundTrainer::WithAgent(const std::function<void(DdpgAgent&)>& fn) {
  std::lock_guard<PiMutex> lock(agent_mutex_);
  fn(*agent_);
}

BackgroundTrainer::Report BackgroundTrainer::report() const {
  std::lock_guard<PiMutex> lock(report_mutex_);
  return report_;
}

void BackgroundTrainer::ResetWindow() {
  std::lock_guard<PiMutex> lock(queue_mutex_);
  reset_window_ = true;
  wake_.notify_one();
}

bool BackgroundTrainer::WaitIdle(int64_t timeout_us) {
  std::unique_lock<PiMutex> lock(queue_mutex_);
  return idle_.wait_for(lock, std::chrono::microseconds(timeout_us), [this] {
    return idle_now_ || stop_;
  }) && idle_now_;
}

void BackgroundTrainer::Stop() {
  {
    std::lock_guard<PiMutex> lock(queue_mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void BackgroundTrainer::PublishReport(int64_t dropped_updates) {
  Report r;
  r.stats = agent_->stats();
  r.replay_size = static_cast<int64_t>(agent_->memory().size());
  r.owed_updates = agent_->owed_updates();
  r.dropped_updates = dropped_updates;
  std::lock_guard<PiMutex> lock(report_mutex_);
  report_ = std::move(r);
}

void BackgroundTrainer::Loop(bool background_priority) {
  // Named for top -H, perf and the scheduler's traces.
  pthread_setname_np(pthread_self(), "hbf-train");
  const std::string priority = background_priority ? MakeThreadBackground().what
                                                   : MakeThreadNormal().what;
  {
    std::lock_guard<PiMutex> lock(report_mutex_);
    priority_ = priority;
  }
  started_.notify_all();
  int64_t dropped = 0;
  std::deque<Transition> batch;
  while (true) {
    bool reset = false;
    {
      std::unique_lock<PiMutex> lock(queue_mutex_);
      const bool owed = agent_->owed_updates() > 0;
      if (queue_.empty() && !owed && !reset_window_ && !stop_) {
        idle_now_ = true;
        idle_.notify_all();
        wake_.wait(
            lock, [this] { return stop_ || reset_window_ || !queue_.empty(); });
      }
      if (stop_) break;
      batch.swap(queue_);
      reset = reset_window_;
      reset_window_ = false;
    }
    {
      std::lock_guard<PiMutex> lock(agent_mutex_);
      if (reset) agent_->ResetWindowStats();
      for (const Transition& t : batch) {
        agent_->Observe(t.obs, t.action, t.reward, t.next_obs, t.absorbing);
      }
      batch.clear();
      dropped += agent_->DropOwedUpdates(max_owed_updates_);
      if (agent_->Train(1) > 0)
        snapshot_->Publish(agent_->ddpg().actor().params());
      PublishReport(dropped);
    }
  }
  std::lock_guard<PiMutex> lock(queue_mutex_);
  idle_now_ = true;
  idle_.notify_all();
}

}  // namespace hbf
