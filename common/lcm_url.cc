#include "common/lcm_url.h"

#include <cerrno>
#include <cstdlib>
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

std::string UdpmGroup(const std::string& url) {
  if (!StartsWith(url, "udpm://")) return "";
  std::string host = url.substr(std::string("udpm://").size());
  host = host.substr(0, host.find('?'));
  host = host.substr(0, host.find(':'));
  return host.empty() ? "239.255.76.67" : host;  // LCM's default group
}

int UdpmReceiveBufferBytes(const std::string& url) {
  if (!StartsWith(url, "udpm://")) return 0;
  const std::string value = QueryValue(url, "recv_buf_size");
  if (value.empty() || value.size() > 10 ||
      value.find_first_not_of("0123456789") != std::string::npos) {
    return 0;
  }
  const long long bytes = std::stoll(value);
  return bytes > 0 && bytes <= 0x7fffffff ? static_cast<int>(bytes) : 0;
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

}  // namespace hbf
