#include "common/wire_check.h"

#include <string>

namespace hbf {

namespace {

// LCM_MAX_MESSAGE_SIZE of LCM 1.3.1 (lcm/lcm.h): no transport delivers more.
constexpr int64_t kMaxMessageBytes = int64_t{1} << 28;
constexpr int64_t kFingerprintBytes = 8;

// The big-endian signed integer of `bytes` bytes at `p` (LCM's encoding).
int64_t ReadSigned(const uint8_t* p, int bytes) {
  uint64_t value = 0;
  for (int i = 0; i < bytes; ++i) value = (value << 8) | p[i];
  const int shift = 64 - 8 * bytes;
  // Sign-extend from `bytes` bytes (an arithmetic shift of the top bits).
  return static_cast<int64_t>(value << shift) >> shift;
}

WireVerdict Refuse(WireProblem problem, int field, int64_t value) {
  WireVerdict verdict;
  verdict.problem = problem;
  verdict.field = field;
  verdict.value = value;
  return verdict;
}

}  // namespace

WireVerdict CheckWire(const WireLayout& layout, const uint8_t* data,
                      int64_t size) {
  if (size > kMaxMessageBytes) return Refuse(WireProblem::kTooLarge, -1, size);
  if (size < kFingerprintBytes || data == nullptr) {
    return Refuse(WireProblem::kTruncated, -1, size);
  }
  const int64_t fingerprint = ReadSigned(data, 8);
  if (fingerprint != layout.fingerprint) {
    return Refuse(WireProblem::kFingerprint, -1, fingerprint);
  }
  if (layout.num_fields > kMaxWireFields) {
    return Refuse(WireProblem::kTooLarge, -1,
                  static_cast<int64_t>(layout.num_fields));
  }
  int64_t values[kMaxWireFields] = {};  // integer scalars, by field index
  int64_t pos = kFingerprintBytes;
  for (size_t i = 0; i < layout.num_fields; ++i) {
    const WireField& f = layout.fields[i];
    const int index = static_cast<int>(i);
    const int64_t left = size - pos;
    switch (f.kind) {
      case WireKind::kScalar:
        if (left < f.element_bytes) {
          return Refuse(WireProblem::kTruncated, index, left);
        }
        if (f.integer) values[i] = ReadSigned(data + pos, f.element_bytes);
        pos += f.element_bytes;
        break;
      case WireKind::kString: {
        if (left < 4) return Refuse(WireProblem::kTruncated, index, left);
        const int64_t length = ReadSigned(data + pos, 4);
        pos += 4;
        // The length counts the terminating NUL: at least 1. lcm-gen's
        // decoder copies length - 1 bytes, so 0 or less must never reach it.
        if (length < 1) {
          return Refuse(WireProblem::kNegativeLength, index, length);
        }
        if (length > size - pos) {
          return Refuse(WireProblem::kBeyondData, index, length);
        }
        pos += length;
        break;
      }
      case WireKind::kArray: {
        int64_t length = f.fixed_length;
        if (f.length_field >= 0) {
          if (static_cast<size_t>(f.length_field) >= i) {
            return Refuse(WireProblem::kTooLarge, index, f.length_field);
          }
          length = values[f.length_field];
        }
        if (length < 0) {
          return Refuse(WireProblem::kNegativeLength, index, length);
        }
        if (length > f.max_length) {
          return Refuse(WireProblem::kAboveLimit, index, length);
        }
        // length <= max_length (small), so the product cannot overflow.
        if (length * f.element_bytes > left) {
          return Refuse(WireProblem::kBeyondData, index, length);
        }
        pos += length * f.element_bytes;
        break;
      }
    }
  }
  WireVerdict verdict;
  verdict.consumed = pos;
  return verdict;
}

std::optional<int64_t> PeekRunId(const WireLayout& layout, const uint8_t* data,
                                 int64_t size) {
  if (!layout.run_id_at_16 || data == nullptr ||
      size < static_cast<int64_t>(kRunIdOffset) + 8) {
    return std::nullopt;
  }
  if (ReadSigned(data, 8) != layout.fingerprint) return std::nullopt;
  return ReadSigned(data + kRunIdOffset, 8);
}

std::string DescribeVerdict(const WireLayout& layout,
                            const WireVerdict& verdict) {
  const std::string type = layout.type_name;
  const bool has_field = verdict.field >= 0 &&
                         static_cast<size_t>(verdict.field) < layout.num_fields;
  const WireField* f = has_field ? &layout.fields[verdict.field] : nullptr;
  const std::string name = f != nullptr ? f->name : "";
  const std::string value = std::to_string(verdict.value);
  // The length field of an array, or the array itself for a fixed length.
  std::string length_name = name + " length";
  if (f != nullptr && f->kind == WireKind::kArray && f->length_field >= 0 &&
      static_cast<size_t>(f->length_field) < layout.num_fields) {
    length_name =
        std::string(layout.fields[f->length_field].name) + " for " + name;
  }
  switch (verdict.problem) {
    case WireProblem::kOk:
      return type + ": well formed, " + std::to_string(verdict.consumed) +
             " bytes";
    case WireProblem::kTooLarge:
      return type + ": " + value + " is larger than LCM's largest message";
    case WireProblem::kTruncated:
      if (f == nullptr) {
        return type + ": does not decode (" + value + " bytes)";
      }
      return type + ": ends inside field " + name + " (" + value +
             " bytes left)";
    case WireProblem::kFingerprint:
      return type + ": fingerprint " + value + " is not the type's";
    case WireProblem::kNegativeLength:
      return type + ": " + length_name + " = " + value +
             (f != nullptr && f->kind == WireKind::kString
                  ? " is below 1 (it counts the terminating NUL)"
                  : " is negative");
    case WireProblem::kAboveLimit:
      return type + ": " + length_name + " = " + value +
             " is above the limit " +
             std::to_string(f != nullptr ? f->max_length : 0);
    case WireProblem::kBeyondData:
      return type + ": " + length_name + " = " + value +
             " needs more bytes than the message has";
  }
  return type + ": unknown problem";
}

}  // namespace hbf
