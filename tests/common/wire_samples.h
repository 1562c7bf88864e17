#pragma once

// Test helpers over the generated wire layouts (common/wire_check.h):
// valid encodings of any type built from its layout alone, the offset of a
// field in an encoding, and forged copies with one length field replaced.
// Used by the wire-check tests, the forged-traffic test and the fuzz seeds.

#include <cstdint>
#include <optional>
#include <vector>

#include "common/random.h"
#include "common/wire_check.h"

namespace hbf::testing {

/// Writes `value` big-endian in `bytes` bytes at `out`.
inline void PutBigEndian(uint8_t* out, int bytes, int64_t value) {
  const auto u = static_cast<uint64_t>(value);
  for (int i = 0; i < bytes; ++i) {
    out[i] = static_cast<uint8_t>(u >> (8 * (bytes - 1 - i)));
  }
}

/// The largest length the arrays sized by field `index` accept; -1 when no
/// array is sized by it.
inline int64_t LimitOfLengthField(const WireLayout& layout, int index) {
  int64_t limit = -1;
  for (size_t i = 0; i < layout.num_fields; ++i) {
    const WireField& f = layout.fields[i];
    if (f.kind == WireKind::kArray && f.length_field == index) {
      limit = limit < 0 ? f.max_length : std::min(limit, f.max_length);
    }
  }
  return limit;
}

/// Indices of the fields that hold a length: integer scalars that size an
/// array, and strings.
inline std::vector<int> LengthFields(const WireLayout& layout) {
  std::vector<int> fields;
  for (size_t i = 0; i < layout.num_fields; ++i) {
    const int index = static_cast<int>(i);
    if (layout.fields[i].kind == WireKind::kString ||
        LimitOfLengthField(layout, index) >= 0) {
      fields.push_back(index);
    }
  }
  return fields;
}

/// A valid encoding of a message of `layout` with run id `run_id`: random
/// values, array lengths uniform in 0..limit and strings of 0..20 letters;
/// with `minimal`, every length 0 and every string empty.
inline std::vector<uint8_t> SampleEncoding(const WireLayout& layout, Rng* rng,
                                           int64_t run_id,
                                           bool minimal = false) {
  std::vector<uint8_t> out(8);
  PutBigEndian(out.data(), 8, layout.fingerprint);
  std::vector<int64_t> values(layout.num_fields, 0);
  for (size_t i = 0; i < layout.num_fields; ++i) {
    const WireField& f = layout.fields[i];
    const size_t at = out.size();
    if (f.kind == WireKind::kScalar) {
      out.resize(at + static_cast<size_t>(f.element_bytes));
      const int64_t limit = LimitOfLengthField(layout, static_cast<int>(i));
      int64_t value = static_cast<int64_t>(rng->NextU64());
      if (limit >= 0) {
        value = minimal
                    ? 0
                    : static_cast<int64_t>(rng->NextU64() %
                                           static_cast<uint64_t>(limit + 1));
      }
      if (i == 1 && layout.run_id_at_16) value = run_id;
      PutBigEndian(out.data() + at, f.element_bytes, value);
      values[i] = value;
    } else if (f.kind == WireKind::kString) {
      const int letters = minimal ? 0 : static_cast<int>(rng->NextU64() % 21);
      out.resize(at + 4 + static_cast<size_t>(letters) + 1);
      PutBigEndian(out.data() + at, 4, letters + 1);
      for (int c = 0; c < letters; ++c) {
        out[at + 4 + static_cast<size_t>(c)] =
            static_cast<uint8_t>('a' + rng->NextU64() % 26);
      }
      out.back() = 0;
    } else {
      const int64_t length = f.length_field >= 0
                                 ? values[static_cast<size_t>(f.length_field)]
                                 : f.fixed_length;
      const size_t bytes = static_cast<size_t>(length * f.element_bytes);
      out.resize(at + bytes);
      for (size_t b = 0; b < bytes; ++b) {
        // Small values: no float NaN whose payload a decoder might change.
        out[at + b] = static_cast<uint8_t>(rng->NextU64() % 64);
      }
    }
  }
  return out;
}

/// The byte offset of field `index` in the valid encoding `bytes` of
/// `layout`; nothing when `bytes` is not one.
inline std::optional<size_t> FieldOffset(const WireLayout& layout,
                                         const std::vector<uint8_t>& bytes,
                                         int index) {
  if (!CheckWire(layout, bytes.data(), static_cast<int64_t>(bytes.size()))
           .ok()) {
    return std::nullopt;
  }
  auto read = [&](size_t at, int width) {
    uint64_t v = 0;
    for (int i = 0; i < width; ++i) v = (v << 8) | bytes[at + i];
    const int shift = 64 - 8 * width;
    return static_cast<int64_t>(v << shift) >> shift;
  };
  std::vector<int64_t> values(layout.num_fields, 0);
  size_t pos = 8;
  for (size_t i = 0; i < layout.num_fields; ++i) {
    if (static_cast<int>(i) == index) return pos;
    const WireField& f = layout.fields[i];
    if (f.kind == WireKind::kScalar) {
      if (f.integer) values[i] = read(pos, f.element_bytes);
      pos += static_cast<size_t>(f.element_bytes);
    } else if (f.kind == WireKind::kString) {
      pos += 4 + static_cast<size_t>(read(pos, 4));
    } else {
      const int64_t length = f.length_field >= 0
                                 ? values[static_cast<size_t>(f.length_field)]
                                 : f.fixed_length;
      pos += static_cast<size_t>(length * f.element_bytes);
    }
  }
  return std::nullopt;
}

/// `bytes` (a valid encoding of `layout`) with the length held by field
/// `index` (an array's length field, or a string's length) set to `value`.
inline std::vector<uint8_t> WithLength(const WireLayout& layout,
                                       std::vector<uint8_t> bytes, int index,
                                       int64_t value) {
  const std::optional<size_t> at = FieldOffset(layout, bytes, index);
  if (!at) return {};
  const WireField& f = layout.fields[static_cast<size_t>(index)];
  const int width = f.kind == WireKind::kString ? 4 : f.element_bytes;
  PutBigEndian(bytes.data() + *at, width, value);
  return bytes;
}

/// The forged lengths every length field is tried with: 2^28, 2^31 - 1, -1,
/// -2^31 and one above the field's limit (or 0 for a string).
inline std::vector<int64_t> ForgedLengths(const WireLayout& layout, int index) {
  const int64_t limit = LimitOfLengthField(layout, index);
  return {int64_t{1} << 28, INT32_MAX, -1, INT32_MIN,
          limit >= 0 ? limit + 1 : 0};
}

}  // namespace hbf::testing
