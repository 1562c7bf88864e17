#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace hbf {

// The bounded check of an encoded LCM message, done on the raw bytes before
// lcm-gen's decoder sees them (docs/security.md, "Bounded decoding").
//
// lcm-gen's C++ decoder sizes every array from its length field and
// zero-fills it before it looks at the bytes that are left, and decodes a
// string of length -2^31 as one of 2^31 - 1 bytes: one forged datagram of
// 60 bytes can make a receiver allocate and touch a gigabyte, or read past
// its buffer. CheckWire() walks the fields of a type's WireLayout (generated
// from lcmtypes/*.lcm by tools/lcm_wire_rules.py, hbf/wire_rules.hpp) and
// accepts a message only when every length is non-negative, within the
// protocol's limit (common/channels.h) and within the bytes that remain, so
// a message it accepts decodes without allocating more than its own size.

/// What a field is on the wire.
enum class WireKind : uint8_t {
  kScalar,  // one primitive value
  kString,  // int32 length (the terminating NUL included), then the bytes
  kArray,   // one-dimensional array of primitives
};

/// One field of a message type, in wire order.
struct WireField {
  const char* name;      // as in the .lcm file
  WireKind kind;         //
  int element_bytes;     // bytes of the scalar or of one array element
  bool integer;          // a scalar integer (it may size an array)
  int length_field;      // kArray: index of the field holding its length,
                         // -1 for a fixed length
  int64_t fixed_length;  // kArray with length_field -1: its length
  int64_t max_length;    // kArray: the largest length accepted
};

/// The wire layout of one message type.
struct WireLayout {
  const char* type_name;    // e.g. "step_t"
  int64_t fingerprint;      // lcm-gen's hash, the first 8 bytes
  const WireField* fields;  // in wire order
  size_t num_fields;        //
  bool run_id_at_16;        // utime then run_id are its first two fields
};

/// The most fields a layout may have (tools/lcm_wire_rules.py checks it).
inline constexpr size_t kMaxWireFields = 64;

/// Byte offset of run_id in an encoded hbf message: after the 8-byte
/// fingerprint and the int64 utime.
inline constexpr size_t kRunIdOffset = 16;

/// Why CheckWire() refused a message.
enum class WireProblem : uint8_t {
  kOk,
  kTooLarge,        // larger than LCM's largest message (2^28 bytes)
  kTruncated,       // ends inside a field
  kFingerprint,     // the first 8 bytes are not the type's fingerprint
  kNegativeLength,  // an array length or string length below its minimum
  kAboveLimit,      // an array length above the protocol's limit
  kBeyondData,      // a length that needs more bytes than remain
};

/// The outcome of CheckWire().
struct WireVerdict {
  WireProblem problem = WireProblem::kOk;
  int field = -1;        // index of the field at fault, -1 for the message
  int64_t value = 0;     // the offending length (or the fingerprint seen)
  int64_t consumed = 0;  // kOk: bytes the message takes (trailing bytes
                         // after them are allowed, as LCM ignores them)
  bool ok() const { return problem == WireProblem::kOk; }
};

/// Checks `size` bytes at `data` as an encoded message of `layout`, without
/// allocating. Never reads outside [data, data + size).
WireVerdict CheckWire(const WireLayout& layout, const uint8_t* data,
                      int64_t size);

/// The run_id of an encoded message of `layout` read at kRunIdOffset, when
/// the bytes carry the layout's fingerprint and are long enough; nothing
/// otherwise (or for a layout without utime, run_id first).
std::optional<int64_t> PeekRunId(const WireLayout& layout, const uint8_t* data,
                                 int64_t size);

/// A sentence naming what is wrong, e.g. "step_t: observation_dim =
/// 268435456 for prev_observation is above the limit 256".
std::string DescribeVerdict(const WireLayout& layout,
                            const WireVerdict& verdict);

/// The layout of message type `Msg`: specialised for every type of
/// lcmtypes/ in the generated hbf/wire_rules.hpp.
template <class Msg>
struct WireRules;

/// Decodes `size` bytes at `data` into `msg` when CheckWire() accepts them
/// (lcm-gen's decoder may still refuse them). Returns the verdict; a refusal
/// of the decoder reads as kTruncated. Include hbf/wire_rules.hpp for the
/// WireRules of the hbf types.
template <class Msg>
WireVerdict CheckedDecode(const void* data, int64_t size, Msg* msg) {
  const WireLayout& layout = WireRules<Msg>::Layout();
  WireVerdict verdict =
      CheckWire(layout, static_cast<const uint8_t*>(data), size);
  if (!verdict.ok()) return verdict;
  if (msg->decode(data, 0, static_cast<int>(size)) < 0) {
    verdict.problem = WireProblem::kTruncated;
    verdict.field = -1;
  }
  return verdict;
}

}  // namespace hbf
