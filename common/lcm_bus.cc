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

#include "common/clock.h"
#include "common/run_key_policy.h"
#include "common/thread_priority.h"

namespace hbf {

namespace {

bool SwitchedOff(const char* variable) {
  const char* setting = std::getenv(variable);
  return setting != nullptr && std::string(setting) == "0";
}

// LCM opens its receive socket at a bus's first subscription, and the bus
// finds it as the socket on the run's port that appeared then: sockets of
// other buses of the process (LCM's or direct ones) must not open meanwhile.
std::mutex& SocketOpeningMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

LcmBus::LcmBus(const std::string& url, int receive_buffer_bytes)
    : url_(WithReceiveBuffer(url, receive_buffer_bytes)) {
  lcm_ = std::make_unique<lcm::LCM>(url_);
  if (!lcm_->good()) {
    throw std::runtime_error("cannot start LCM on '" + url_ +
                             "' (for udpm:// a multicast route is needed, e.g. "
                             "'ip route add 224.0.0.0/4 dev lo')");
  }
  filter_port_ = SwitchedOff("HBF_KERNEL_FILTER") ? -1 : UdpmPort(url_);
  // The direct socket takes only its own channels through the kernel
  // filter: without one it would wake for every datagram of the run.
  // HBF_DIRECT_RECEIVE=0 keeps the control path on LCM's receive thread
  // (for A/B measurements, docs/real-time.md).
  direct_allowed_ = filter_port_ > 0 && !SwitchedOff("HBF_DIRECT_RECEIVE");
  udpm_ = UdpmPort(url_) > 0;
  if (!udpm_) {
    direct_status_ = "direct receive: off (not a udpm bus)";
  } else if (filter_port_ <= 0) {
    direct_status_ = "direct receive: off (HBF_KERNEL_FILTER=0)";
  } else if (!direct_allowed_) {
    direct_status_ = "direct receive: off (HBF_DIRECT_RECEIVE=0)";
  }
}

LcmBus::~LcmBus() = default;

void LcmBus::SetRunKey(const RunKey& key) {
  std::lock_guard<PiMutex> lock(publish_mutex_);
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
  std::lock_guard<PiMutex> lock(publish_mutex_);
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
  // Its receive thread starts then too, found the same way (a thread that
  // some other code starts meanwhile leaves it unknown).
  std::unique_lock<std::mutex> lock(SocketOpeningMutex(), std::defer_lock);
  std::vector<int> before;
  std::vector<pid_t> threads_before;
  if (first) {
    lock.lock();
    threads_before = ProcessThreads();
    if (wanted) before = UdpSocketsBoundTo(filter_port_);
  }
  lcm::Subscription* raw =
      lcm_->subscribe(channel_regex, &SubscriptionBase::Dispatch, sub.get());
  raw->setQueueCapacity(0);  // unbounded: never drop silently
  subscriptions_.push_back(std::move(sub));
  if (first) {
    std::vector<pid_t> started;
    for (const pid_t tid : ProcessThreads()) {
      if (std::find(threads_before.begin(), threads_before.end(), tid) ==
          threads_before.end()) {
        started.push_back(tid);
      }
    }
    if (started.size() == 1) receive_thread_ = started[0];
  }
  if (wanted && first) {
    std::vector<int> opened;
    for (const int fd : UdpSocketsBoundTo(filter_port_)) {
      if (std::find(before.begin(), before.end(), fd) == before.end()) {
        opened.push_back(fd);
      }
    }
    if (opened.size() == 1) receive_fd_ = opened[0];
  }
  if (lock.owns_lock()) lock.unlock();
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

bool LcmBus::AddDirectSubscription(const std::string& channel_regex,
                                   std::unique_ptr<SubscriptionBase>* sub) {
  if (!direct_allowed_) return false;
  const std::optional<ChannelMatch> match = ChannelMatchOf(channel_regex);
  if (!match || match->literal.empty()) {  // e.g. ".*"
    if (!direct_) {
      direct_status_ = "direct receive: off ('" + channel_regex +
                       "' is not a channel or a prefix of channels)";
    }
    return false;
  }
  std::vector<ChannelMatch> matches = direct_matches_;
  matches.push_back(*match);
  if (!direct_) {
    std::string why;
    {
      std::lock_guard<std::mutex> lock(SocketOpeningMutex());
      direct_ = DirectReceiver::Open(url_, matches,
                                     UdpmReceiveBufferBytes(url_), &why);
    }
    if (!direct_) {
      direct_allowed_ = false;  // one refusal is enough
      direct_status_ = "direct receive: off (" + why + ")";
      return false;
    }
  } else if (!direct_->SetMatches(matches)) {
    return false;  // this channel through LCM, the others stay direct
  }
  direct_matches_ = std::move(matches);
  direct_subscriptions_.push_back(std::move(*sub));
  direct_status_ = "direct receive: on";
  for (const ChannelMatch& m : direct_matches_) {
    direct_status_ += (&m == &direct_matches_.front() ? " (" : ", ") +
                      m.literal + (m.prefix ? "*" : "");
  }
  direct_status_ += ")";
  return true;
}

int LcmBus::HandleDirect() {
  ShortLcmMessage message;
  const DirectReceiver::Result result = direct_->Receive(&message);
  if (result == DirectReceiver::Result::kNone) return 0;
  ++dispatch_;  // a new message for Authenticate()
  if (result == DirectReceiver::Result::kMalformed) {
    counters_.decode_errors++;
    last_decode_error_ =
        "a datagram on the direct socket that is not a short LCM message on "
        "its channels";
    return 1;
  }
  lcm::ReceiveBuffer buffer{};
  buffer.data = const_cast<uint8_t*>(message.data);
  buffer.data_size = static_cast<uint32_t>(message.size);
  buffer.recv_utime = WallMicros();
  for (size_t i = 0; i < direct_subscriptions_.size(); ++i) {
    if (ChannelMatches(direct_matches_[i], message.channel)) {
      direct_subscriptions_[i]->Dispatch(&buffer, message.channel);
    }
  }
  if (handler_error_)
    std::rethrow_exception(std::exchange(handler_error_, nullptr));
  return 1;
}

int LcmBus::HandleTimeout(int timeout_ms) {
  if (direct_) return HandleTimeoutUs(int64_t{timeout_ms} * 1000);
  return HandleLcm(timeout_ms);
}

int LcmBus::HandleLcm(int timeout_ms) {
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

int LcmBus::PollSockets(int64_t timeout_us, bool direct_only,
                        bool* direct_ready, bool* lcm_ready) {
  // LCM 1.3.1's udpm getFileno() takes a lock and sets up its receive side
  // on every call, and gives its queue's pipe, which never changes; tcpq's
  // is its socket, new at each reconnection, or -1 while it has none.
  int lcm_fileno = lcm_fileno_;
  if (lcm_fileno < 0) {
    lcm_fileno = lcm_->getFileno();
    if (udpm_) lcm_fileno_ = lcm_fileno;
  }
  pollfd fds[2] = {};
  fds[0].fd = direct_only ? -1 : lcm_fileno;  // poll skips a negative fd
  fds[0].events = POLLIN;
  const nfds_t count = direct_ ? 2 : 1;
  if (direct_) {
    fds[1].fd = direct_->fd();
    fds[1].events = POLLIN;
  }
  timespec wait{};
  wait.tv_sec =
      static_cast<time_t>(std::max<int64_t>(0, timeout_us) / 1'000'000);
  wait.tv_nsec =
      static_cast<long>(std::max<int64_t>(0, timeout_us) % 1'000'000 * 1000);
  const int ready = ::ppoll(fds, count, &wait, nullptr);
  if (ready < 0) {
    if (errno == EINTR) return 0;  // a signal: the caller checks for a stop
    throw std::runtime_error("LCM receive failed on " + url_);
  }
  *lcm_ready = fds[0].revents != 0;
  *direct_ready = direct_ && fds[1].revents != 0;
  return ready;
}

int LcmBus::HandleTimeoutUs(int64_t timeout_us) {
  // One wait for both sockets, ended at once by a datagram already pending
  // (no read ahead of it: on a virtual machine every system call of a
  // member's step is paid 16 times a step). The direct socket first: on
  // one host a sender's datagrams then reach the handlers in the order it
  // sent them (a step before the run's end, which is in LCM's queue only
  // after LCM's thread has read it, when the step is already in the direct
  // socket's).
  bool direct_ready = false;
  bool lcm_ready = false;
  if (PollSockets(timeout_us, false, &direct_ready, &lcm_ready) == 0) {
    return 0;
  }
  if (direct_ready && HandleDirect() > 0) return 1;
  return lcm_ready ? HandleLcm(0) : 0;
}

int LcmBus::HandleControlTimeoutUs(int64_t timeout_us) {
  if (!direct_) return HandleTimeoutUs(timeout_us);
  bool direct_ready = false;
  bool lcm_ready = false;
  if (PollSockets(timeout_us, true, &direct_ready, &lcm_ready) == 0) return 0;
  return direct_ready ? HandleDirect() : 0;
}

int LcmBus::HandlePending() {
  int handled = 0;
  if (!direct_) {
    while (HandleLcm(0) > 0) handled++;
    return handled;
  }
  // One poll says whether anything is pending at all (the common case of a
  // learner after its step: nothing, one system call); the direct socket is
  // then read until it is empty before LCM's is looked at again.
  while (true) {
    bool direct_ready = false;
    bool lcm_ready = false;
    if (PollSockets(0, false, &direct_ready, &lcm_ready) == 0) break;
    int n = 0;
    if (direct_ready) {
      while (HandleDirect() > 0) n++;
    }
    if (n == 0 && lcm_ready) n = HandleLcm(0);
    if (n == 0) break;
    handled += n;
  }
  return handled;
}

std::string ConfigureRealtimeReceive(LcmBus* bus, bool realtime_priority) {
  std::string line = bus->direct_receive_status();
  if (!bus->direct_receive_active() || !realtime_priority) return line;
  if (bus->receive_thread() == 0) {
    return line + "; LCM's receive thread not found, left real-time";
  }
  return line + "; LCM's receive thread (no control message passes it) " +
         MakeThreadNormal(bus->receive_thread()).what;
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
