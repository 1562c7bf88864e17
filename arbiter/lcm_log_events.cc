#include "arbiter/lcm_log_events.h"

#include <cstdint>
#include <cstdio>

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

}  // namespace

LogExtent ForEachLogEvent(
    const std::string& path,
    const std::function<bool(const lcm::LogEvent&)>& visit) {
  std::FILE* probe = std::fopen(path.c_str(), "rb");
  if (probe == nullptr) throw std::runtime_error(path + ": cannot open");
  std::fseek(probe, 0, SEEK_END);
  LogExtent extent;
  extent.file_bytes = std::ftell(probe);
  std::fclose(probe);

  lcm::LogFile log(path, "r");
  if (!log.good()) throw std::runtime_error(path + ": not a readable LCM log");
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
    if (!visit(*event)) {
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

bool IsProposalChannel(const std::string& channel) {
  return channel.compare(0, sizeof(kProposalPrefix) - 1, kProposalPrefix) == 0;
}

}  // namespace hbf
