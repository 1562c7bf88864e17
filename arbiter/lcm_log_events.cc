#include "arbiter/lcm_log_events.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>

#include "common/message_auth.h"

namespace hbf {
namespace {

const char kProposalPrefix[] = "HBF_PROPOSAL_";
constexpr uint32_t kLogSync = 0xEDA1DA01;      // LCM's event sync word
constexpr int32_t kMaxLogChannelBytes = 1000;  // what LCM 1.3.1 accepts

int64_t BigEndian(const unsigned char* p, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return bytes == 4 ? static_cast<int32_t>(v) : static_cast<int64_t>(v);
}

// Whether the event LCM reads next from `file` (it scans for the sync word
// from the current position, as LCM does) has a channel and a payload that
// fit in the file. LCM 1.3.1 allocates payload length + 1 bytes computed in
// int32 and reads into it unchecked: a length of 2^31 - 1 crashed the
// reader, and a large one allocated what it said. Leaves the position as it
// was.
bool NextEventFits(std::FILE* file, int64_t file_bytes) {
  const long start = std::ftell(file);
  if (start < 0) return false;
  uint32_t sync = 0;
  bool found = false;
  for (int c = std::fgetc(file); c != EOF; c = std::fgetc(file)) {
    sync = (sync << 8) | static_cast<uint32_t>(c);
    if (sync == kLogSync) {
      found = true;
      break;
    }
  }
  unsigned char header[24];  // event number, timestamp, two lengths
  bool fits =
      found && std::fread(header, 1, sizeof(header), file) == sizeof(header);
  if (fits) {
    const int64_t channel_bytes = BigEndian(header + 16, 4);
    const int64_t data_bytes = BigEndian(header + 20, 4);
    const int64_t left = file_bytes - std::ftell(file);
    fits = channel_bytes > 0 && channel_bytes < kMaxLogChannelBytes &&
           data_bytes >= 0 && channel_bytes + data_bytes <= left;
  }
  std::fseek(file, start, SEEK_SET);
  return fits;
}

// Whether `size` bytes at `data` end in what looks like an authentication
// trailer (its magic where a trailer starts).
bool EndsInTrailerMagic(const void* data, int64_t size) {
  if (size < static_cast<int64_t>(kAuthTrailerBytes)) return false;
  const auto* bytes = static_cast<const uint8_t*>(data);
  return std::memcmp(bytes + size - static_cast<int64_t>(kAuthTrailerBytes),
                     kAuthMagic, sizeof(kAuthMagic)) == 0;
}

std::string Plural(int64_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// "a without a trailer, b with a MAC that is not the key's, c replayed".
std::string RefusalCounts(const LogAuth& auth) {
  return std::to_string(auth.no_trailer) + " without a trailer, " +
         std::to_string(auth.bad_mac) + " with a MAC that is not the key's, " +
         std::to_string(auth.replayed) + " replayed";
}

}  // namespace

LogExtent ForEachLogEvent(
    const std::string& path,
    const std::function<bool(const lcm::LogEvent&)>& visit, LogAuth* auth) {
  std::FILE* probe = std::fopen(path.c_str(), "rb");
  if (probe == nullptr) throw std::runtime_error(path + ": cannot open");
  std::fseek(probe, 0, SEEK_END);
  LogExtent extent;
  extent.file_bytes = std::ftell(probe);
  std::fclose(probe);

  lcm::LogFile log(path, "r");
  if (!log.good()) throw std::runtime_error(path + ": not a readable LCM log");
  std::unique_ptr<MessageVerifier> verifier;
  if (auth != nullptr) {
    const RunKey* key = auth->key;
    *auth = LogAuth{};
    auth->key = key;
    if (key != nullptr) verifier = std::make_unique<MessageVerifier>(*key);
  }
  lcm::LogEvent stripped;  // a verified event without its trailer
  // An event on disk: sync word, event number, timestamp, two lengths, the
  // channel and the payload.
  // Each event's lengths are checked against the file before LCM reads it;
  // an event that does not fit ends the whole events (the log is cut).
  while (NextEventFits(log.getFilePtr(), extent.file_bytes)) {
    const lcm::LogEvent* event = log.readNextEvent();
    if (event == nullptr) break;
    extent.whole_bytes += 4 + 8 + 8 + 4 + 4 +
                          static_cast<int64_t>(event->channel.size()) +
                          event->datalen;
    ++extent.events;
    const lcm::LogEvent* visited = event;
    if (verifier) {
      if (event->channel == kLcmSelfTestChannel) {
        ++auth->self_test;
        continue;
      }
      const AuthVerdict verdict = verifier->Verify(
          event->channel, static_cast<const uint8_t*>(event->data),
          event->datalen);
      if (!verdict.ok()) {
        switch (verdict.problem) {
          case AuthProblem::kNoTrailer:
            ++auth->no_trailer;
            break;
          case AuthProblem::kBadMac:
            ++auth->bad_mac;
            break;
          default:
            ++auth->replayed;
            break;
        }
        if (auth->first_refusal.empty()) {
          auth->first_refusal = "event " + std::to_string(event->eventnum) +
                                " on " + event->channel + ": " +
                                DescribeAuth(verdict);
        }
        continue;
      }
      ++auth->verified;
      stripped.eventnum = event->eventnum;
      stripped.timestamp = event->timestamp;
      stripped.channel = event->channel;
      stripped.data = event->data;
      stripped.datalen = static_cast<int32_t>(verdict.message_bytes);
      visited = &stripped;
    } else if (auth != nullptr &&
               EndsInTrailerMagic(event->data, event->datalen)) {
      ++auth->unverified;
    }
    if (!visit(*visited)) {
      extent.stopped_early = true;
      break;
    }
  }
  return extent;
}

std::string CutWarning(const std::string& path, const LogExtent& extent) {
  return path + ": only " + std::to_string(extent.events) + " whole events (" +
         std::to_string(extent.whole_bytes) + " of " +
         std::to_string(extent.file_bytes) +
         " bytes): the log was cut or is corrupt after them; the rest is "
         "ignored";
}

std::string DescribeLogAuth(const LogAuth& auth) {
  if (auth.key == nullptr) {
    if (auth.unverified == 0) return "";
    return Plural(auth.unverified, "event carries", "events carry") +
           " an authentication trailer; none was verified (no key given)";
  }
  std::string text =
      "authentication: " + Plural(auth.verified, "event", "events") +
      " verified, " + std::to_string(auth.refused()) + " refused (" +
      RefusalCounts(auth) + ")";
  if (auth.self_test > 0) {
    text +=
        ", " +
        Plural(auth.self_test, "LCM self-test event", "LCM self-test events") +
        " skipped";
  }
  if (!auth.first_refusal.empty()) {
    text += "; first refused: " + auth.first_refusal;
  }
  return text;
}

void RequireSomeVerified(const std::string& path, const LogAuth& auth) {
  if (auth.key == nullptr || auth.verified > 0 || auth.refused() == 0) return;
  std::string why;
  if (auth.no_trailer == auth.refused()) {
    why = "none carries a trailer: the log was recorded in a run without a key";
  } else if (auth.bad_mac > 0) {
    why =
        "their MACs are not this key's: the log was signed with another "
        "key (another run's?), or altered";
  } else {
    why = "every one is a replay";
  }
  throw std::runtime_error(
      path + ": not one event verifies with the key (" +
      std::to_string(auth.refused()) + " refused: " + RefusalCounts(auth) +
      "; first refused: " + auth.first_refusal + "): " + why);
}

bool IsProposalChannel(const std::string& channel) {
  return channel.compare(0, sizeof(kProposalPrefix) - 1, kProposalPrefix) == 0;
}

}  // namespace hbf
