#include "common/key_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace hbf {
namespace {

std::string Errno() { return std::strerror(errno); }

// Closes a descriptor on every path.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

RunKey ReadKeyFile(const std::string& path) {
  const std::string what = "key file '" + path + "'";
  if (path.empty()) throw std::invalid_argument("key file: no path given");
  Fd fd(open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK));
  if (fd.get() < 0) {
    throw std::invalid_argument("cannot open " + what + ": " + Errno() +
                                " (make one with 'hbf-keygen FILE')");
  }
  struct stat st {};
  if (fstat(fd.get(), &st) != 0) {
    throw std::invalid_argument("cannot stat " + what + ": " + Errno());
  }
  if (!S_ISREG(st.st_mode)) {
    throw std::invalid_argument(what + " is not a regular file");
  }
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    throw std::invalid_argument(
        what + " is accessible by its group or by others (mode " +
        std::to_string((st.st_mode >> 6) & 7) +
        std::to_string((st.st_mode >> 3) & 7) + std::to_string(st.st_mode & 7) +
        "); a run key must be readable by its owner only: chmod 600 '" + path +
        "'");
  }
  if (st.st_size != static_cast<off_t>(kRunKeyBytes)) {
    throw std::invalid_argument(
        what + " has " + std::to_string(st.st_size) + " bytes; a run key has " +
        std::to_string(kRunKeyBytes) + " (make one with 'hbf-keygen FILE')");
  }
  RunKey key{};
  size_t done = 0;
  while (done < key.size()) {
    const ssize_t n = read(fd.get(), key.data() + done, key.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw std::invalid_argument("cannot read " + what + ": " +
                                  (n < 0 ? Errno() : "it is shorter now"));
    }
    done += static_cast<size_t>(n);
  }
  return key;
}

void WriteKeyFile(const std::string& path, const RunKey& key, bool force) {
  const std::string what = "key file '" + path + "'";
  const int flags =
      O_WRONLY | O_CREAT | O_CLOEXEC | O_NOFOLLOW | (force ? O_TRUNC : O_EXCL);
  Fd fd(open(path.c_str(), flags, 0600));
  if (fd.get() < 0) {
    if (errno == EEXIST) {
      throw std::invalid_argument(
          what + " exists; refusing to overwrite it (--force replaces it)");
    }
    throw std::runtime_error("cannot create " + what + ": " + Errno());
  }
  // An existing file replaced with --force keeps its old mode otherwise.
  if (fchmod(fd.get(), 0600) != 0) {
    throw std::runtime_error("cannot chmod 600 " + what + ": " + Errno());
  }
  size_t done = 0;
  while (done < key.size()) {
    const ssize_t n = write(fd.get(), key.data() + done, key.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw std::runtime_error("cannot write " + what + ": " + Errno());
    done += static_cast<size_t>(n);
  }
  if (fsync(fd.get()) != 0) {
    throw std::runtime_error("cannot write " + what + ": " + Errno());
  }
}

}  // namespace hbf
