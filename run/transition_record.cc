#include "run/transition_record.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace hbf {

namespace {

constexpr char kMagic[8] = {'H', 'B', 'F', 'T', 'R', 'E', 'C', '\0'};
constexpr size_t kHeaderBytes = 8 + 4 * 4 + 8;
// The buffer is written out when it grows past this.
constexpr size_t kFlushBytes = 1 << 20;

void PutU32(std::string* out, uint32_t x) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>(x >> (8 * i)));
}
void PutU64(std::string* out, uint64_t x) {
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<char>(x >> (8 * i)));
}
uint32_t GetU32(const unsigned char* p) {
  uint32_t x = 0;
  for (int i = 0; i < 4; ++i) x |= uint32_t{p[i]} << (8 * i);
  return x;
}
uint64_t GetU64(const unsigned char* p) {
  uint64_t x = 0;
  for (int i = 0; i < 8; ++i) x |= uint64_t{p[i]} << (8 * i);
  return x;
}
void PutFloats(std::string* out, const float* x, int n) {
  for (int i = 0; i < n; ++i) {
    uint32_t bits;
    std::memcpy(&bits, &x[i], 4);
    PutU32(out, bits);
  }
}
void GetFloats(const unsigned char* p, int n, std::vector<float>* x) {
  x->resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const uint32_t bits = GetU32(p + 4 * i);
    std::memcpy(&(*x)[static_cast<size_t>(i)], &bits, 4);
  }
}

std::string Header(int64_t run_id, int obs_dim, int action_dim) {
  std::string h(kMagic, 8);
  PutU32(&h, kTransitionRecordVersion);
  PutU32(&h, static_cast<uint32_t>(obs_dim));
  PutU32(&h, static_cast<uint32_t>(action_dim));
  PutU32(&h, 0);
  PutU64(&h, static_cast<uint64_t>(run_id));
  return h;
}

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("transition record '" + path + "': " + what);
}

void WriteAll(int fd, const std::string& path, const char* data, size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      Fail(path, std::string("cannot write: ") + std::strerror(errno));
    }
    data += w;
    n -= static_cast<size_t>(w);
  }
}

// Checks the header of the open file `fd` and returns the whole records
// it holds.
int64_t CheckHeader(int fd, const std::string& path, int64_t run_id,
                    int obs_dim, int action_dim) {
  struct stat st;
  if (::fstat(fd, &st) != 0) Fail(path, std::strerror(errno));
  unsigned char h[kHeaderBytes];
  if (static_cast<size_t>(st.st_size) < kHeaderBytes ||
      ::pread(fd, h, kHeaderBytes, 0) != static_cast<ssize_t>(kHeaderBytes)) {
    Fail(path, "too short for its header");
  }
  if (std::memcmp(h, kMagic, 8) != 0) Fail(path, "not a transition record");
  if (GetU32(h + 8) != kTransitionRecordVersion) {
    Fail(path, "version " + std::to_string(GetU32(h + 8)) + ", this build " +
                   "reads " + std::to_string(kTransitionRecordVersion));
  }
  if (GetU32(h + 12) != static_cast<uint32_t>(obs_dim) ||
      GetU32(h + 16) != static_cast<uint32_t>(action_dim)) {
    Fail(path, "widths " + std::to_string(GetU32(h + 12)) + " x " +
                   std::to_string(GetU32(h + 16)) + ", the run's are " +
                   std::to_string(obs_dim) + " x " +
                   std::to_string(action_dim));
  }
  if (static_cast<int64_t>(GetU64(h + 24)) != run_id) {
    Fail(path, "of run " + std::to_string(GetU64(h + 24)) + ", not run " +
                   std::to_string(run_id));
  }
  return static_cast<int64_t>((static_cast<size_t>(st.st_size) - kHeaderBytes) /
                              TransitionRecordBytes(obs_dim, action_dim));
}

}  // namespace

size_t TransitionRecordBytes(int observation_dim, int action_dim) {
  return 4 * static_cast<size_t>(2 * observation_dim + action_dim) + 8 + 1;
}

TransitionRecordWriter::TransitionRecordWriter(const std::string& path,
                                               int64_t run_id,
                                               int observation_dim,
                                               int action_dim, int64_t keep)
    : path_(path),
      obs_dim_(observation_dim),
      action_dim_(action_dim),
      record_bytes_(TransitionRecordBytes(observation_dim, action_dim)) {
  if (keep < 0) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0)
      Fail(path, std::string("cannot create: ") + std::strerror(errno));
    const std::string header = Header(run_id, observation_dim, action_dim);
    WriteAll(fd_, path_, header.data(), header.size());
    return;
  }
  fd_ = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd_ < 0) Fail(path, std::string("cannot open: ") + std::strerror(errno));
  try {
    const int64_t whole =
        CheckHeader(fd_, path, run_id, observation_dim, action_dim);
    if (whole < keep) {
      Fail(path, "holds " + std::to_string(whole) + " transitions, the set " +
                     "needs " + std::to_string(keep));
    }
    const off_t size = static_cast<off_t>(
        kHeaderBytes + static_cast<size_t>(keep) * record_bytes_);
    if (::ftruncate(fd_, size) != 0 || ::lseek(fd_, size, SEEK_SET) != size) {
      Fail(path, std::string("cannot cut back: ") + std::strerror(errno));
    }
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
  count_ = keep;
}

TransitionRecordWriter::~TransitionRecordWriter() {
  if (fd_ < 0) return;
  try {
    Flush();
  } catch (const std::exception&) {
    // The destructor cannot report it; a set never counts on an unflushed
    // record (Flush() first).
  }
  ::close(fd_);
}

void TransitionRecordWriter::Append(const float* observation,
                                    const float* action, double reward,
                                    const float* next_observation,
                                    bool absorbing) {
  PutFloats(&buffer_, observation, obs_dim_);
  PutFloats(&buffer_, action, action_dim_);
  uint64_t bits;
  std::memcpy(&bits, &reward, 8);
  PutU64(&buffer_, bits);
  PutFloats(&buffer_, next_observation, obs_dim_);
  buffer_.push_back(absorbing ? 1 : 0);
  ++count_;
  if (buffer_.size() >= kFlushBytes) {
    WriteAll(fd_, path_, buffer_.data(), buffer_.size());
    buffer_.clear();
  }
}

void TransitionRecordWriter::Flush() {
  if (!buffer_.empty()) {
    WriteAll(fd_, path_, buffer_.data(), buffer_.size());
    buffer_.clear();
  }
  if (::fsync(fd_) != 0) {
    Fail(path_, std::string("cannot sync: ") + std::strerror(errno));
  }
}

void ReadTransitionRecord(
    const std::string& path, int64_t run_id, int observation_dim,
    int action_dim, int64_t count,
    const std::function<void(const RecordedTransition&)>& visit) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) Fail(path, std::string("cannot open: ") + std::strerror(errno));
  try {
    const int64_t whole =
        CheckHeader(fd, path, run_id, observation_dim, action_dim);
    if (whole < count) {
      Fail(path, "holds " + std::to_string(whole) + " transitions, " +
                     std::to_string(count) + " are needed");
    }
    const size_t bytes = TransitionRecordBytes(observation_dim, action_dim);
    // Read in chunks of whole records.
    const size_t chunk_records = std::max<size_t>(1, (1 << 20) / bytes);
    std::vector<unsigned char> chunk(chunk_records * bytes);
    RecordedTransition t;
    int64_t done = 0;
    off_t offset = static_cast<off_t>(kHeaderBytes);
    while (done < count) {
      const size_t n = static_cast<size_t>(
          std::min<int64_t>(count - done, static_cast<int64_t>(chunk_records)));
      size_t got = 0;
      while (got < n * bytes) {
        const ssize_t r = ::pread(fd, chunk.data() + got, n * bytes - got,
                                  offset + static_cast<off_t>(got));
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) Fail(path, "cannot read");
        got += static_cast<size_t>(r);
      }
      for (size_t i = 0; i < n; ++i) {
        const unsigned char* p = chunk.data() + i * bytes;
        GetFloats(p, observation_dim, &t.observation);
        p += 4 * observation_dim;
        GetFloats(p, action_dim, &t.action);
        p += 4 * action_dim;
        const uint64_t bits = GetU64(p);
        std::memcpy(&t.reward, &bits, 8);
        p += 8;
        GetFloats(p, observation_dim, &t.next_observation);
        p += 4 * observation_dim;
        t.absorbing = *p != 0;
        visit(t);
      }
      done += static_cast<int64_t>(n);
      offset += static_cast<off_t>(n * bytes);
    }
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
}

}  // namespace hbf
