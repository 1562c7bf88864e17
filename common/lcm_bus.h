#pragma once

#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "common/channel_filter.h"
#include "common/direct_receiver.h"
#include "common/key_file.h"
#include "common/lcm_url.h"
#include "common/message_auth.h"
#include "common/pi_mutex.h"
#include "common/wire_check.h"
#include "hbf/wire_rules.hpp"

namespace hbf {

/// What the bus saw that it did not pass on, and what it passed on.
struct BusCounters {
  std::atomic<int64_t> delivered{0};        // decoded and handed to a handler
  std::atomic<int64_t> decode_errors{0};    // undecodable datagrams (bad
                                            // fingerprint, truncated, garbage,
                                            // a length beyond the data or
                                            // above the protocol's limit)
  std::atomic<int64_t> foreign_run{0};      // for another run (dropped before
                                            // decoding)
  std::atomic<int64_t> unauthenticated{0};  // with a run key: no valid
                                            // trailer, a wrong MAC or a
                                            // replayed sequence (dropped
                                            // before anything else)
  std::atomic<int64_t> published{0};        // messages handed to the network
  std::atomic<int64_t> publish_errors{0};   // messages that could not be
                                            // (e.g. no multicast route)
  std::atomic<int> last_publish_errno{0};   // errno of the last failure, 0
                                            // for an encoding failure
};

/// A small, typed layer over one lcm::LCM handle, shared by every process.
///
/// * Subscriptions never drop silently: their queues are unbounded
///   (LCM 1.3.1's default keeps about 30 messages and drops the newest).
/// * Decoding happens here, so undecodable datagrams are counted instead of
///   only printed by LCM. Every message is checked on its raw bytes against
///   its type's wire layout first (common/wire_check.h): no length field
///   makes the bus allocate more than the datagram it received.
/// * With a run key (SetRunKey()), every message published carries an
///   authentication trailer (common/message_auth.h), and every message
///   received must carry a valid one: the MAC and the sender's sequence
///   are checked on the raw datagram first, before the run filter and the
///   wire check; a message that fails is counted (unauthenticated) and
///   dropped. Without a key nothing is added or checked.
/// * With a run filter set, messages of other runs are counted and dropped,
///   from the run id at its fixed offset, before they are decoded.
/// * An exception thrown by a handler (e.g. a file that cannot be written)
///   never unwinds through LCM's C code: the bus catches it, hands the rest
///   of that message to no other handler, and rethrows it from the
///   Handle*() call that dispatched the message, on the caller's side.
///
/// Publishing is thread-safe; Handle*() must be called from one thread.
class LcmBus {
 public:
  /// Connects to `url` (after WithReceiveBuffer). Throws std::runtime_error
  /// when LCM cannot start, e.g. without a multicast route.
  explicit LcmBus(const std::string& url,
                  int receive_buffer_bytes = kDefaultReceiveBufferBytes);
  ~LcmBus();
  LcmBus(const LcmBus&) = delete;
  LcmBus& operator=(const LcmBus&) = delete;

  const std::string& url() const { return url_; }

  /// Only messages whose run_id equals `run_id` reach run-filtered handlers;
  /// 0 accepts every run.
  void SetRunFilter(int64_t run_id) { run_filter_.store(run_id); }
  int64_t run_filter() const { return run_filter_.load(); }

  /// Authenticates this bus's traffic with `key` from now on (call it
  /// before the first publish and subscription): a random sender id, a
  /// signed trailer on every published message, a verified one required on
  /// every received message.
  void SetRunKey(const RunKey& key);
  bool authenticated() const { return signer_ != nullptr; }

  /// Encodes and publishes `msg` on `channel`. Returns false on failure and
  /// counts it with its errno (publish_errors, last_publish_errno): LCM's
  /// udpm transport keeps its send socket, so once the cause is gone (a
  /// multicast route is back) the next publish succeeds by itself.
  template <class Msg>
  bool Publish(const std::string& channel, const Msg& msg) {
    const int size = msg.getEncodedSize();
    std::vector<uint8_t> buffer(static_cast<size_t>(size));
    if (msg.encode(buffer.data(), 0, size) != size) {
      counters_.last_publish_errno = 0;
      counters_.publish_errors++;
      return false;
    }
    return PublishRaw(channel, buffer.data(), size);
  }

  /// Publishes `size` encoded bytes on `channel` (with a run key, followed
  /// by a trailer), counted as Publish() does.
  bool PublishRaw(const std::string& channel, const uint8_t* data, int size);

  /// The text of the errno of the last failed publish ("encoding failed"
  /// for an encoding failure, "" when none failed).
  std::string LastPublishError() const;

  /// Subscribes `handler` to channels matching `channel_regex` (LCM's
  /// implicitly anchored regular expression). With `filter_run`, messages
  /// whose run_id differs from the run filter are counted and dropped.
  template <class Msg>
  void Subscribe(const std::string& channel_regex,
                 std::function<void(const Msg&, const std::string&)> handler,
                 bool filter_run = true) {
    auto sub = std::make_unique<TypedSubscription<Msg>>(
        this, std::move(handler), filter_run);
    AddSubscription(channel_regex, std::move(sub));
  }

  /// As Subscribe(), for a channel on the run's control path: on a udpm
  /// bus the handling thread reads its datagrams from a socket of its own
  /// (common/direct_receiver.h), one wake-up instead of LCM's two, and they
  /// are dispatched before anything LCM holds. Falls back to Subscribe()
  /// (direct_receive_status() says why) for a regular expression the
  /// kernel filter cannot express, a bus that is not udpm, a socket that
  /// cannot be opened, HBF_KERNEL_FILTER=0 or HBF_DIRECT_RECEIVE=0.
  template <class Msg>
  void SubscribeDirect(
      const std::string& channel_regex,
      std::function<void(const Msg&, const std::string&)> handler,
      bool filter_run = true) {
    std::unique_ptr<SubscriptionBase> sub =
        std::make_unique<TypedSubscription<Msg>>(this, std::move(handler),
                                                 filter_run);
    if (!AddDirectSubscription(channel_regex, &sub)) {
      AddSubscription(channel_regex, std::move(sub));
    }
  }

  /// Subscribes `handler` to the raw bytes of every message on channels
  /// matching `channel_regex`, undecoded (e.g. to record a log).
  void SubscribeRaw(
      const std::string& channel_regex,
      std::function<void(const lcm::ReceiveBuffer&, const std::string&)>
          handler) {
    auto sub = std::make_unique<RawSubscription>(this, std::move(handler));
    AddSubscription(channel_regex, std::move(sub));
  }

  /// Dispatches one message, waiting at most `timeout_ms` for it. Returns 1
  /// when a message was handled, 0 on timeout. Throws on a transport error,
  /// and rethrows what a handler threw.
  int HandleTimeout(int timeout_ms);

  /// As HandleTimeout(), waiting at most `timeout_us` microseconds: the
  /// precision a real-time loop needs (LCM's own wait is in milliseconds).
  int HandleTimeoutUs(int64_t timeout_us);

  /// As HandleTimeoutUs(), waiting for the direct subscriptions only (the
  /// control path of a real-time step): whatever comes through LCM waits
  /// for the next other Handle*() call instead of waking the caller within
  /// the step. Without direct receive the same as HandleTimeoutUs().
  int HandleControlTimeoutUs(int64_t timeout_us);

  /// Dispatches everything already pending without waiting (stops at, and
  /// rethrows, the first exception of a handler).
  int HandlePending();

  const BusCounters& counters() const { return counters_; }

  /// Whether SubscribeDirect() subscriptions are read from this bus's own
  /// socket, and, when not, why (e.g. "direct receive: off (not a udpm
  /// bus)"); "" before the first SubscribeDirect().
  bool direct_receive_active() const { return direct_ != nullptr; }
  const std::string& direct_receive_status() const { return direct_status_; }

  /// Why the last undecodable message was refused (DescribeVerdict(), with
  /// its channel); "" when none was. Read it from the thread that calls
  /// Handle*().
  const std::string& last_decode_error() const { return last_decode_error_; }

  /// Why the last unauthenticated message was refused (DescribeAuth(), with
  /// its channel); "" when none was. Read it from the thread that calls
  /// Handle*().
  const std::string& last_auth_error() const { return last_auth_error_; }

  /// Whether the kernel drops datagrams of unsubscribed channels before they
  /// wake this process (common/channel_filter.h): true for udpm buses whose
  /// subscriptions are all literal names or `PREFIX.*`, unless the
  /// environment sets HBF_KERNEL_FILTER=0.
  bool kernel_filter_active() const { return kernel_filter_active_; }

  /// The kernel's id of LCM's receive thread (LCM 1.3.1 udpm starts it at
  /// the first Subscribe()), or 0 when there is none or it is unknown.
  pid_t receive_thread() const { return receive_thread_; }

 private:
  struct SubscriptionBase;

  // With a run key: whether the message LCM dispatches now is authentic
  // (verified once per dispatch, however many subscriptions it reaches),
  // and its size without the trailer in `*size`. Counts a refusal. Without
  // a key: true, `*size` unchanged.
  bool Authenticate(const lcm::ReceiveBuffer* buffer,
                    const std::string& channel, int64_t* size);

  // Subscribes `sub` with an unbounded queue (never drop silently), finds
  // LCM's receive socket at the first subscription and attaches (or, for a
  // subscription a filter cannot express, removes) the channel filter.
  void AddSubscription(const std::string& channel_regex,
                       std::unique_ptr<SubscriptionBase> sub);

  // Takes `*sub` as a direct subscription when the bus can: returns false,
  // `*sub` untouched, when it cannot.
  bool AddDirectSubscription(const std::string& channel_regex,
                             std::unique_ptr<SubscriptionBase>* sub);

  // LCM's dispatch of one message (HandleTimeout() without direct receive).
  int HandleLcm(int timeout_ms);

  // Waits at most `timeout_us` for LCM's queue (unless `direct_only`) or
  // the direct socket to have something: the number of them that have (0
  // on timeout or a signal), which in `*direct_ready` and `*lcm_ready`.
  int PollSockets(int64_t timeout_us, bool direct_only, bool* direct_ready,
                  bool* lcm_ready);

  // Dispatches one datagram of the direct socket if one is pending: 1 when
  // one was (a message, or a malformed datagram counted), else 0.
  int HandleDirect();

  struct SubscriptionBase {
    explicit SubscriptionBase(LcmBus* bus_in) : bus(bus_in) {}
    virtual ~SubscriptionBase() = default;
    // What LCM calls: OnRaw, with every exception caught and kept for
    // HandleTimeout() (an exception must not unwind through LCM's C code,
    // which would leave it inconsistent: the next receive would abort).
    void Dispatch(const lcm::ReceiveBuffer* buffer,
                  const std::string& channel) {
      if (bus->handler_error_) return;  // rethrown when LCM returns
      try {
        OnRaw(buffer, channel);
      } catch (...) {
        bus->handler_error_ = std::current_exception();
      }
    }
    virtual void OnRaw(const lcm::ReceiveBuffer* buffer,
                       const std::string& channel) = 0;
    LcmBus* bus;
  };

  template <class Msg>
  struct TypedSubscription : SubscriptionBase {
    TypedSubscription(LcmBus* bus_in,
                      std::function<void(const Msg&, const std::string&)> fn,
                      bool filter)
        : SubscriptionBase(bus_in),
          handler(std::move(fn)),
          filter_run(filter) {}
    void OnRaw(const lcm::ReceiveBuffer* buffer,
               const std::string& channel) override {
      int64_t size = buffer->data_size;
      // Authenticity first: a forged datagram reaches no parser.
      if (!bus->Authenticate(buffer, channel, &size)) return;
      const auto* bytes = static_cast<const uint8_t*>(buffer->data);
      const WireLayout& layout = WireRules<Msg>::Layout();
      const int64_t filter = bus->run_filter_.load();
      // Another run's message is dropped before anything is decoded.
      if (filter_run && filter != 0) {
        const std::optional<int64_t> run_id = PeekRunId(layout, bytes, size);
        if (run_id && *run_id != filter) {
          bus->counters_.foreign_run++;
          return;
        }
      }
      // lcm-gen's decoder sizes an array from its length field before it
      // checks the buffer: the lengths are checked on the raw bytes first.
      WireVerdict verdict = CheckWire(layout, bytes, size);
      Msg msg;
      if (verdict.ok()) {
        try {
          if (msg.decode(buffer->data, 0, static_cast<int>(size)) < 0) {
            verdict.problem = WireProblem::kTruncated;
          }
        } catch (const std::exception&) {
          verdict.problem = WireProblem::kTruncated;
        }
      }
      if (!verdict.ok()) {
        bus->counters_.decode_errors++;
        bus->last_decode_error_ =
            channel + ": " + DescribeVerdict(layout, verdict);
        return;
      }
      if (filter_run && filter != 0 && msg.run_id != filter) {
        bus->counters_.foreign_run++;
        return;
      }
      bus->counters_.delivered++;
      handler(msg, channel);
    }
    std::function<void(const Msg&, const std::string&)> handler;
    bool filter_run;
  };

  struct RawSubscription : SubscriptionBase {
    RawSubscription(
        LcmBus* bus_in,
        std::function<void(const lcm::ReceiveBuffer&, const std::string&)> fn)
        : SubscriptionBase(bus_in), handler(std::move(fn)) {}
    void OnRaw(const lcm::ReceiveBuffer* buffer,
               const std::string& channel) override {
      int64_t size = buffer->data_size;
      if (!bus->Authenticate(buffer, channel, &size)) return;
      bus->counters_.delivered++;
      handler(*buffer, channel);
    }
    std::function<void(const lcm::ReceiveBuffer&, const std::string&)> handler;
  };

  std::string url_;
  std::unique_ptr<lcm::LCM> lcm_;
  // The port whose receive socket gets the channel filter; -1 for no filter
  // (not udpm, HBF_KERNEL_FILTER=0, or a subscription it cannot express).
  int filter_port_ = -1;
  int receive_fd_ = -1;  // LCM's udpm receive socket, once found
  bool udpm_ = false;
  int lcm_fileno_ = -1;       // udpm: what LCM's getFileno() gave, once asked
  pid_t receive_thread_ = 0;  // LCM's receive thread, once found
  bool kernel_filter_active_ = false;
  std::vector<ChannelMatch> filter_matches_;
  std::vector<std::unique_ptr<SubscriptionBase>> subscriptions_;
  // Direct receive: the socket, and the subscriptions it serves.
  bool direct_allowed_ = false;
  std::string direct_status_;
  std::unique_ptr<DirectReceiver> direct_;
  std::vector<ChannelMatch> direct_matches_;
  std::vector<std::unique_ptr<SubscriptionBase>> direct_subscriptions_;
  std::exception_ptr handler_error_;  // thrown by a handler, not yet rethrown
  std::string last_decode_error_;     // see last_decode_error()
  std::string last_auth_error_;       // see last_auth_error()
  std::unique_ptr<MessageSigner> signer_;      // with a run key
  std::unique_ptr<MessageVerifier> verifier_;  // with a run key
  uint64_t dispatch_ = 0;                      // HandleTimeout() calls so far
  uint64_t verified_dispatch_ = 0;             // the dispatch last verified
  bool verified_ok_ = false;                   // its outcome
  int64_t verified_size_ = 0;                  // its size without the trailer
  std::atomic<int64_t> run_filter_{0};
  // With priority inheritance: a real-time thread's publish must not wait
  // for a normal-priority thread of the process (a learner's heartbeat)
  // that was preempted while publishing.
  PiMutex publish_mutex_;
  BusCounters counters_;
};

/// For a real-time process: where direct receive carries the control path
/// (and `realtime_priority`, run.realtime_priority), LCM's receive thread
/// carries none of it and goes back to normal scheduling, so that the
/// statuses and heartbeats it reads never preempt control work. Returns
/// the line to print: direct_receive_status(), and what was done with the
/// receive thread.
std::string ConfigureRealtimeReceive(LcmBus* bus, bool realtime_priority);

/// Applies the run-key policy to `bus` (common/run_key_policy.h): with
/// `key_file`, authenticates its traffic with that key; with `insecure`,
/// prints InsecureWarning() for `who` (e.g. "[learner 3]") on stderr.
/// Throws std::invalid_argument as ResolveRunKey() does.
void ConfigureRunKey(LcmBus* bus, const std::string& key_file, bool insecure,
                     const std::string& who);

}  // namespace hbf
