#include "common/lcm_bus.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>

namespace hbf {

namespace {

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// Value of `key` in the query part of `url`, or "" when absent.
std::string QueryValue(const std::string& url, const std::string& key) {
  const size_t query = url.find('?');
  if (query == std::string::npos) return "";
  size_t pos = query + 1;
  while (pos < url.size()) {
    size_t end = url.find('&', pos);
    if (end == std::string::npos) end = url.size();
    const std::string item = url.substr(pos, end - pos);
    const size_t eq = item.find('=');
    if (item.substr(0, eq) == key) {
      return eq == std::string::npos ? "" : item.substr(eq + 1);
    }
    pos = end + 1;
  }
  return "";
}

}  // namespace

std::string WithReceiveBuffer(const std::string& url, int bytes) {
  if (!StartsWith(url, "udpm://") || bytes <= 0) return url;
  if (url.find("recv_buf_size=") != std::string::npos) return url;
  const char separator = url.find('?') == std::string::npos ? '?' : '&';
  return url + separator + "recv_buf_size=" + std::to_string(bytes);
}

int UdpmPort(const std::string& url) {
  if (!StartsWith(url, "udpm://")) return -1;
  std::string host = url.substr(std::string("udpm://").size());
  host = host.substr(0, host.find('?'));
  const size_t colon = host.find(':');
  if (colon == std::string::npos) return 7667;  // LCM's default port
  const std::string digits = host.substr(colon + 1);
  if (digits.empty() || digits.size() > 5 ||
      digits.find_first_not_of("0123456789") != std::string::npos) {
    return -1;
  }
  const int port = std::stoi(digits);
  return port > 0 && port < 65536 ? port : -1;
}

int LcmUrlTtl(const std::string& url) {
  if (!StartsWith(url, "udpm://")) return -1;
  const std::string ttl = QueryValue(url, "ttl");
  if (ttl.empty()) return 0;
  try {
    size_t used = 0;
    const int value = std::stoi(ttl, &used);
    if (used != ttl.size()) return -2;
    return value;
  } catch (const std::exception&) {
    return -2;
  }
}

void ValidateLcmUrl(const std::string& url, bool allow_routed_ttl) {
  const bool known = StartsWith(url, "udpm://") || StartsWith(url, "memq://") ||
                     StartsWith(url, "file://") || StartsWith(url, "tcpq://");
  if (!known) {
    throw std::invalid_argument(
        "lcm url '" + url +
        "': accepted schemes are udpm://, memq://, file:// and tcpq://");
  }
  if (StartsWith(url, "udpm://")) {
    const int ttl = LcmUrlTtl(url);
    if (ttl < 0) {
      throw std::invalid_argument("lcm url '" + url +
                                  "': ttl must be an integer");
    }
    if (ttl > 1 && !allow_routed_ttl) {
      throw std::invalid_argument(
          "lcm url '" + url +
          "': ttl must be 0 (this host) or 1 (the LAN); larger values "
          "reach routed networks and are refused");
    }
  }
}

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
      lcm_->subscribe(channel_regex, &SubscriptionBase::OnRaw, sub.get());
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
  const int status = lcm_->handleTimeout(timeout_ms);
  if (status < 0) {
    if (errno == EINTR) return 0;  // a signal: the caller checks for a stop
    throw std::runtime_error("LCM receive failed on " + url_);
  }
  return status > 0 ? 1 : 0;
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

SequenceTracker::Verdict SequenceTracker::Observe(int64_t seq) {
  if (!started_) {
    started_ = true;
    last_ = seq;
    return Verdict::kFirst;
  }
  if (seq == last_ + 1) {
    last_ = seq;
    return Verdict::kNext;
  }
  if (seq > last_ + 1) {
    gaps_ += seq - last_ - 1;
    last_ = seq;
    return Verdict::kGap;
  }
  if (seq == last_) {
    duplicates_++;
    return Verdict::kDuplicate;
  }
  old_++;
  return Verdict::kOld;
}

}  // namespace hbf
