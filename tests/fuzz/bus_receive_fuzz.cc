// Fuzz target bus_receive: one datagram of any message type through
// LcmBus's receive path (the run-id peek, the bounded wire check, lcm-gen's
// decoder, the handler), over memq:// so that the real subscription code
// runs. Input: one byte, then the encoded message. The message goes to
// the type whose fingerprint it starts with; one that starts with no
// type's fingerprint goes to type number byte % kNumWireTypes of
// hbf/wire_rules.hpp's list (file-name order), so that a seed stays with
// its type when a type is added (tests/fuzz/bus_seeds_main.cc writes the
// seeds).
//
// Checked: every datagram is counted exactly once (delivered, undecodable
// or foreign); a delivered message is no larger than the datagram; and
// where CheckWire() accepts bytes, lcm-gen decodes exactly the bytes it
// said they take (the generated layout and lcm-gen agree).
#include <memory>
#include <string>
#include <vector>

#include "common/lcm_bus.h"
#include "tests/fuzz/fuzz_target.h"

namespace hbf {
namespace {

constexpr int64_t kRun = 42;

struct Harness {
  LcmBus bus{"memq://"};
  int64_t delivered_size = -1;  // encoded size of the last delivered message
};

template <class Msg>
void SubscribeOne(Harness* h, int index) {
  h->bus.Subscribe<Msg>(
      "T" + std::to_string(index),
      [h](const Msg& msg, const std::string&) {
        h->delivered_size = msg.getEncodedSize();
      },
      /*filter_run=*/index % 2 == 0);
}

template <class... T>
void SubscribeAll(Harness* h, WireTypeList<T...>) {
  int index = 0;
  (SubscribeOne<T>(h, index++), ...);
}

// The differential check of type number `index`.
template <class Msg>
void Differential(const uint8_t* data, size_t size) {
  const WireVerdict verdict =
      CheckWire(WireRules<Msg>::Layout(), data, static_cast<int64_t>(size));
  if (!verdict.ok()) return;
  Msg msg;
  const int decoded = msg.decode(data, 0, static_cast<int>(size));
  if (decoded != verdict.consumed) {
    fuzz::Finding(std::string(Msg::getTypeName()) + ": CheckWire says " +
                  std::to_string(verdict.consumed) + " bytes, lcm-gen " +
                  std::to_string(decoded));
  }
}

// The type number of `message`: that of the type whose fingerprint it
// starts with, else `choice` % kNumWireTypes.
template <class... T>
int TypeOf(uint8_t choice, const uint8_t* message, size_t size,
           WireTypeList<T...>) {
  int found = -1;
  if (size >= 8) {
    uint64_t fingerprint = 0;
    for (int i = 0; i < 8; ++i) fingerprint = (fingerprint << 8) | message[i];
    int index = 0;
    ((found < 0 && static_cast<uint64_t>(WireRules<T>::Layout().fingerprint) ==
                       fingerprint
          ? found = index
          : 0,
      ++index),
     ...);
  }
  return found >= 0 ? found : choice % kNumWireTypes;
}

template <class... T>
void DifferentialOf(int wanted, const uint8_t* data, size_t size,
                    WireTypeList<T...>) {
  int index = 0;
  ((index++ == wanted ? Differential<T>(data, size) : void()), ...);
}

Harness* GetHarness() {
  static Harness* h = [] {
    auto* harness = new Harness;
    SubscribeAll(harness, AllWireTypes{});
    harness->bus.SetRunFilter(kRun);
    return harness;
  }();
  return h;
}

}  // namespace
}  // namespace hbf

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using hbf::BusCounters;
  if (size < 1 || size > 65536) return 0;
  hbf::Harness* h = hbf::GetHarness();
  const uint8_t* message = data + 1;
  const size_t message_size = size - 1;
  const int type =
      hbf::TypeOf(data[0], message, message_size, hbf::AllWireTypes{});
  hbf::DifferentialOf(type, message, message_size, hbf::AllWireTypes{});

  const BusCounters& c = h->bus.counters();
  const int64_t before =
      c.delivered.load() + c.decode_errors.load() + c.foreign_run.load();
  h->delivered_size = -1;
  if (!h->bus.PublishRaw("T" + std::to_string(type), message,
                         static_cast<int>(message_size))) {
    hbf::fuzz::Finding("memq publish failed");
  }
  while (h->bus.HandleTimeout(0) > 0) {
  }
  const int64_t after =
      c.delivered.load() + c.decode_errors.load() + c.foreign_run.load();
  if (after != before + 1) {
    hbf::fuzz::Finding("a datagram was counted " +
                       std::to_string(after - before) + " times");
  }
  if (h->delivered_size > static_cast<int64_t>(message_size)) {
    hbf::fuzz::Finding(
        "delivered a message of " + std::to_string(h->delivered_size) +
        " bytes from a datagram of " + std::to_string(message_size));
  }
  return 0;
}
