#pragma once

#include <optional>
#include <string>

#include "common/key_file.h"

namespace hbf {

// When a process must authenticate its traffic (docs/security.md,
// "Authenticated traffic"): always when given a key; a ttl=1 run (traffic
// that leaves the host) refuses to start without one unless explicitly
// told to run insecure; on one host (ttl=0) a key is optional.

/// The run key for a bus on `url`: read from `key_file` when it is not
/// empty; nothing for an unauthenticated bus. Throws std::invalid_argument
/// (exit 2) for a bad key file, for a ttl=1 URL without a key unless
/// `insecure`, and for a key file given together with `insecure`.
std::optional<RunKey> ResolveRunKey(const std::string& url,
                                    const std::string& key_file, bool insecure);

/// The warning line a process prints when it runs with `insecure`
/// (`who`, e.g. "[learner 3]"; `url` its LCM URL).
std::string InsecureWarning(const std::string& who, const std::string& url);

}  // namespace hbf
