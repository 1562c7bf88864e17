#include "common/lcm_bus.h"

#include <poll.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include "common/run_key_policy.h"

namespace hbf {

LcmBus::LcmBus(const std::string& url, int receive_buffer_bytes)
    : url_(WithReceiveBuffer(url, receive_buffer_bytes)) {
  lcm_ = std::make_unique<lcm::LCM>(url_);
  if (!lcm_->good()) {
    throw std::runtime_error("cannot start LCM on '" + url_ +
                             "' (for udpm:// a multicast route is needed, e.g. "
                             "'ip route add 224.0.0.0/4 dev lo')");
  }
  const char* setting = std::getenv("HBF_KERNEL_FILTER");
  const bool switched_off = setting != nullptr && std::string(setting) == "0";
  filter_port_ = switched_off ? -1 : UdpmPort(url_);
}

LcmBus::~LcmBus() = default;

void LcmBus::SetRunKey(const RunKey& key) {
  std::lock_guard<std::mutex> lock(publish_mutex_);
  signer_ = std::make_unique<MessageSigner>(key, RandomSenderId());
  verifier_ = std::make_unique<MessageVerifier>(key);
}

bool LcmBus::Authenticate(const lcm::ReceiveBuffer* buffer,
                          const std::string& channel, int64_t* size) {
  if (!verifier_) return true;
  // LCM hands one message to every matching subscription within one
  // HandleTimeout(): verify it once, or its sequence would read as a
  // replay at the second subscription.
  if (verified_dispatch_ != dispatch_) {
    verified_dispatch_ = dispatch_;
    const AuthVerdict verdict = verifier_->Verify(
        channel, static_cast<const uint8_t*>(buffer->data), buffer->data_size);
    verified_ok_ = verdict.ok();
    verified_size_ = verdict.message_bytes;
    if (!verified_ok_) {
      counters_.unauthenticated++;
      last_auth_error_ = channel + ": " + DescribeAuth(verdict);
    }
  }
  *size = verified_size_;
  return verified_ok_;
}

bool LcmBus::PublishRaw(const std::string& channel, const uint8_t* data,
                        int size) {
  // LCM's udpm publish is thread-safe, tcpq's is not: serialise here (and
  // so errno is this call's, and sequences go out in their order).
  std::lock_guard<std::mutex> lock(publish_mutex_);
  std::vector<uint8_t> signed_bytes;
  if (signer_) {
    signed_bytes.reserve(static_cast<size_t>(size) + kAuthTrailerBytes);
    signed_bytes.assign(data, data + size);
    signer_->Sign(channel, &signed_bytes);
    data = signed_bytes.data();
    size = static_cast<int>(signed_bytes.size());
  }
  errno = 0;
  if (lcm_->publish(channel, data, static_cast<unsigned>(size)) != 0) {
    counters_.last_publish_errno = errno;
    counters_.publish_errors++;
    return false;
  }
  counters_.published++;
  return true;
}

std::string LcmBus::LastPublishError() const {
  if (counters_.publish_errors.load() == 0) return "";
  const int code = counters_.last_publish_errno.load();
  if (code == 0) return "encoding failed";
  return std::strerror(code);
}

void LcmBus::AddSubscription(const std::string& channel_regex,
                             std::unique_ptr<SubscriptionBase> sub) {
  const bool wanted = filter_port_ > 0;
  const bool first = subscriptions_.empty();
  // LCM opens its receive socket at the first subscription; the socket that
  // appears then, bound to the run's port, is this bus's. Buses of one
  // process take their first subscription one at a time, so a second bus
  // cannot be mistaken for this one.
  static std::mutex first_subscription_mutex;
  std::unique_lock<std::mutex> lock(first_subscription_mutex, std::defer_lock);
  std::vector<int> before;
  if (wanted && first) {
    lock.lock();
    before = UdpSocketsBoundTo(filter_port_);
  }
  lcm::Subscription* raw =
      lcm_->subscribe(channel_regex, &SubscriptionBase::Dispatch, sub.get());
  raw->setQueueCapacity(0);  // unbounded: never drop silently
  subscriptions_.push_back(std::move(sub));
  if (wanted && first) {
    std::vector<int> opened;
    for (const int fd : UdpSocketsBoundTo(filter_port_)) {
      if (std::find(before.begin(), before.end(), fd) == before.end()) {
        opened.push_back(fd);
      }
    }
    if (opened.size() == 1) receive_fd_ = opened[0];
    lock.unlock();
  }
  if (!wanted || receive_fd_ < 0) return;
  const std::optional<ChannelMatch> match = ChannelMatchOf(channel_regex);
  if (!match || (match->prefix && match->literal.empty())) {
    // A regular expression the filter cannot express, or the logger's ".*"
    // (every datagram is wanted): no filter at all.
    filter_port_ = -1;
    kernel_filter_active_ = false;
    DetachSocketFilter(receive_fd_);
    return;
  }
  filter_matches_.push_back(*match);
  kernel_filter_active_ =
      AttachSocketFilter(receive_fd_, BuildChannelFilter(filter_matches_));
  if (!kernel_filter_active_) {
    filter_port_ = -1;
    DetachSocketFilter(receive_fd_);
  }
}

int LcmBus::HandleTimeout(int timeout_ms) {
  // LCM dispatches at most one message per call.
  errno = 0;
  ++dispatch_;  // a new message for Authenticate()
  const int status = lcm_->handleTimeout(timeout_ms);
  if (handler_error_) {
    // LCM has returned and released the message: now the handler's
    // exception may go on to the caller.
    std::rethrow_exception(std::exchange(handler_error_, nullptr));
  }
  if (status < 0) {
    if (errno == EINTR) return 0;  // a signal: the caller checks for a stop
    throw std::runtime_error("LCM receive failed on " + url_);
  }
  return status > 0 ? 1 : 0;
}

int LcmBus::HandleTimeoutUs(int64_t timeout_us) {
  pollfd fd{};
  fd.fd = lcm_->getFileno();
  fd.events = POLLIN;
  timespec wait{};
  wait.tv_sec =
      static_cast<time_t>(std::max<int64_t>(0, timeout_us) / 1'000'000);
  wait.tv_nsec =
      static_cast<long>(std::max<int64_t>(0, timeout_us) % 1'000'000 * 1000);
  const int ready = ::ppoll(&fd, 1, &wait, nullptr);
  if (ready < 0) {
    if (errno == EINTR) return 0;  // a signal: the caller checks for a stop
    throw std::runtime_error("LCM receive failed on " + url_);
  }
  return ready > 0 ? HandleTimeout(0) : 0;
}

int LcmBus::HandlePending() {
  int handled = 0;
  while (true) {
    const int n = HandleTimeout(0);
    if (n == 0) break;
    handled += n;
  }
  return handled;
}

void ConfigureRunKey(LcmBus* bus, const std::string& key_file, bool insecure,
                     const std::string& who) {
  const std::optional<RunKey> key =
      ResolveRunKey(bus->url(), key_file, insecure);
  if (insecure) {
    std::fprintf(stderr, "%s\n", InsecureWarning(who, bus->url()).c_str());
  }
  if (key) bus->SetRunKey(*key);
}

}  // namespace hbf
