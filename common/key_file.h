#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace hbf {

/// Bytes of a run key (docs/security.md, "Authenticated traffic").
inline constexpr size_t kRunKeyBytes = 32;

/// A run key: the secret every process of an authenticated run shares.
using RunKey = std::array<uint8_t, kRunKeyBytes>;

/// Reads the key file at `path`: a regular file of exactly kRunKeyBytes
/// bytes, readable by its owner only. Throws std::invalid_argument naming
/// the file and what is wrong (missing, a wrong size, group- or
/// other-readable: "chmod 600 FILE").
RunKey ReadKeyFile(const std::string& path);

/// Writes `key` to a new file `path` with mode 0600. Refuses an existing
/// file (std::invalid_argument) unless `force`, which replaces it and sets
/// its mode to 0600. Throws std::runtime_error when it cannot write.
void WriteKeyFile(const std::string& path, const RunKey& key, bool force);

}  // namespace hbf
