#include "common/run_key_policy.h"

#include <stdexcept>
#include <string>

#include "common/lcm_url.h"

namespace hbf {

std::optional<RunKey> ResolveRunKey(const std::string& url,
                                    const std::string& key_file,
                                    bool insecure) {
  if (!key_file.empty()) {
    if (insecure) {
      throw std::invalid_argument(
          "both a key file ('" + key_file +
          "') and insecure (lcm.insecure / --insecure) are given: choose one");
    }
    return ReadKeyFile(key_file);
  }
  if (LcmUrlTtl(url) >= 1 && !insecure) {
    throw std::invalid_argument(
        "'" + url +
        "' reaches other hosts (ttl=1), and its traffic must be "
        "authenticated: make a run key with 'hbf-keygen FILE', copy it to "
        "every host (mode 0600) and give it to every process with "
        "'--key-file FILE' (hbf-sim: --lcm.key_file FILE); or run without "
        "authentication, on an isolated network only, with --insecure "
        "(hbf-sim: --lcm.insecure true)");
  }
  return std::nullopt;
}

std::string InsecureWarning(const std::string& who, const std::string& url) {
  return who + " WARNING: insecure: traffic on '" + url +
         "' is not authenticated; anyone who can reach the run's multicast "
         "group can forge or replay any message (docs/security.md)";
}

}  // namespace hbf
