#include "common/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "common/check.h"

namespace hbf {

namespace {

std::string ErrnoText() { return std::strerror(errno); }

}  // namespace

void MakeDirectories(const std::string& path) {
  if (path.empty()) return;
  std::string partial;
  size_t pos = 0;
  while (pos != std::string::npos) {
    pos = path.find('/', pos + 1);
    partial = path.substr(0, pos);
    if (partial.empty()) continue;
    if (::mkdir(partial.c_str(), 0755) != 0 && errno != EEXIST) {
      throw std::runtime_error("cannot create folder '" + partial +
                               "': " + ErrnoText());
    }
  }
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0 || !S_ISDIR(info.st_mode)) {
    throw std::runtime_error("'" + path + "' is not a folder");
  }
}

bool SameFolder(const std::string& a, const std::string& b) {
  struct stat sa {
  }, sb{};
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 &&
         sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

std::string ReadFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw std::runtime_error("cannot read '" + path + "': " + ErrnoText());
  }
  std::ostringstream out;
  out << file.rdbuf();
  return out.str();
}

namespace {

// Rewrites the CSV file `path` with its header and the whole rows `keep`
// accepts (given the row's index and its text); returns the rows removed.
int64_t FilterCsvRows(
    const std::string& path,
    const std::function<bool(const std::string& header, int64_t index,
                             const std::string& row)>& keep) {
  if (::access(path.c_str(), F_OK) != 0) return 0;
  const std::string text = ReadFile(path);
  const size_t header_end = text.find('\n');
  if (header_end == std::string::npos) {
    throw std::runtime_error("cannot cut back '" + path + "': no header line");
  }
  const std::string header = text.substr(0, header_end);
  std::string kept = text.substr(0, header_end + 1);
  int64_t removed = 0;
  int64_t index = 0;
  size_t begin = header_end + 1;
  while (begin < text.size()) {
    const size_t end = text.find('\n', begin);
    if (end == std::string::npos) break;  // cut off by a crash
    if (keep(header, index++, text.substr(begin, end - begin))) {
      kept.append(text, begin, end + 1 - begin);
    } else {
      ++removed;
    }
    begin = end + 1;
  }
  if (kept.size() != text.size()) WriteFileAtomically(path, kept);
  return removed;
}

// The cells of a CSV line (hbf's cells hold no commas).
std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  size_t begin = 0;
  while (true) {
    const size_t end = line.find(',', begin);
    cells.push_back(line.substr(begin, end - begin));
    if (end == std::string::npos) return cells;
    begin = end + 1;
  }
}

}  // namespace

int64_t CutCsvRows(const std::string& path, const std::string& column,
                   int64_t limit) {
  int index = -1;
  return FilterCsvRows(
      path, [&](const std::string& header, int64_t, const std::string& row) {
        const auto fail = [&](const std::string& what) {
          throw std::runtime_error("cannot cut back '" + path + "': " + what);
        };
        if (index < 0) {
          const std::vector<std::string> names = SplitCells(header);
          for (size_t i = 0; i < names.size(); ++i) {
            if (names[i] == column) index = static_cast<int>(i);
          }
          if (index < 0) fail("no column '" + column + "'");
        }
        const std::vector<std::string> cells = SplitCells(row);
        if (static_cast<size_t>(index) >= cells.size()) fail("a row is short");
        const std::string& cell = cells[static_cast<size_t>(index)];
        char* end = nullptr;
        const long long value = std::strtoll(cell.c_str(), &end, 10);
        if (cell.empty() || *end != '\0') {
          fail("a row's " + column + " '" + cell + "' is not an integer");
        }
        return value < limit;
      });
}

int64_t KeepCsvRows(const std::string& path, int64_t rows) {
  return FilterCsvRows(path, [&](const std::string&, int64_t index,
                                 const std::string&) { return index < rows; });
}

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  const std::string temp =
      path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
  // Every failure names `path` (what the caller asked for) and removes the
  // temporary file, so a full disk leaves no empty or torn temporary behind.
  const auto fail = [&](const std::string& what, int fd) {
    const std::string error = ErrnoText();
    if (fd >= 0) ::close(fd);
    ::unlink(temp.c_str());
    throw std::runtime_error(what + " '" + path + "': " + error);
  };
  const int fd =
      ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot write", -1);
  size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n =
        ::write(fd, contents.data() + written, contents.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", fd);
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) fail("cannot write", fd);
  if (::close(fd) != 0) fail("cannot write", -1);
  if (::rename(temp.c_str(), path.c_str()) != 0) fail("cannot replace", -1);
}

void OverwriteFileInPlace(const std::string& path,
                          const std::string& contents) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    throw std::runtime_error("cannot write '" + path + "': " + ErrnoText());
  }
  size_t written = 0;
  bool ok = true;
  while (ok && written < contents.size()) {
    const ssize_t n =
        ::pwrite(fd, contents.data() + written, contents.size() - written,
                 static_cast<off_t>(written));
    if (n < 0 && errno == EINTR) continue;
    if (n == 0) errno = EIO;  // no progress: never loop forever
    ok = n > 0;
    if (ok) written += static_cast<size_t>(n);
  }
  ok = ok && ::ftruncate(fd, static_cast<off_t>(contents.size())) == 0 &&
       ::fsync(fd) == 0;
  const std::string error = ok ? "" : ErrnoText();
  if (::close(fd) != 0 && ok) {
    throw std::runtime_error("cannot write '" + path + "': " + ErrnoText());
  }
  if (!ok) throw std::runtime_error("cannot write '" + path + "': " + error);
}

CsvWriter::CsvWriter(const std::string& path,
                     const std::vector<std::string>& header, Mode mode)
    : path_(path), columns_(header.size()) {
  if (mode == Mode::kAppend) {
    std::string first;
    for (size_t i = 0; i < header.size(); ++i) {
      first += (i > 0 ? "," : "") + header[i];
    }
    first += '\n';
    std::string old;
    if (std::FILE* in = std::fopen(path.c_str(), "r")) {
      char buffer[4096];
      size_t n;
      while ((n = std::fread(buffer, 1, sizeof(buffer), in)) > 0) {
        old.append(buffer, n);
      }
      std::fclose(in);
    }
    if (old.compare(0, first.size(), first) == 0) {
      // Drop a last row cut off in the middle, then append.
      const size_t keep = old.rfind('\n') + 1;
      if (keep < old.size() && ::truncate(path.c_str(), keep) != 0) {
        throw std::runtime_error("cannot write '" + path + "': " + ErrnoText());
      }
      fd_ =
          ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
      if (fd_ < 0) {
        throw std::runtime_error("cannot write '" + path + "': " + ErrnoText());
      }
      size_ = static_cast<off_t>(keep);
      return;
    }
  }
  fd_ = ::open(path.c_str(),
               O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error("cannot write '" + path + "': " + ErrnoText());
  }
  try {
    WriteRow(header);
  } catch (...) {
    ::close(fd_);  // no destructor runs for a constructor that throws
    throw;
  }
}

CsvWriter::~CsvWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void CsvWriter::WriteRow(const std::vector<std::string>& cells) {
  WriteRows({cells});
}

void CsvWriter::WriteRows(const std::vector<std::vector<std::string>>& rows) {
  std::string line;
  for (const std::vector<std::string>& cells : rows) {
    HBF_CHECK(cells.size() == columns_);
    for (size_t i = 0; i < cells.size(); ++i) {
      if (i > 0) line += ',';
      line += cells[i];
    }
    line += '\n';
  }
  if (line.empty()) return;
  // One write per call (O_APPEND); a short write (a full disk) is retried
  // for the rest, and a row that still cannot be written whole is cut off
  // again (all of them), so that the file always ends with a whole row.
  size_t written = 0;
  while (written < line.size()) {
    const ssize_t n =
        ::write(fd_, line.data() + written, line.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n == 0) errno = EIO;  // no progress: never loop forever
    if (n <= 0) break;
    written += static_cast<size_t>(n);
  }
  if (written < line.size()) {
    std::string message = "cannot write '" + path_ + "': " + ErrnoText();
    if (written > 0 && ::ftruncate(fd_, size_) != 0) {
      message += " (and cannot cut off the partial row: " + ErrnoText() + ")";
    }
    throw std::runtime_error(message);
  }
  size_ += static_cast<off_t>(line.size());
}

std::string FormatExact(double x) {
  // The shortest of %.15g .. %.17g that reads back to the same double.
  char text[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(text, sizeof(text), "%.*g", digits, x);
    if (std::strtod(text, nullptr) == x) break;
  }
  return text;
}

std::string FormatShort(double x, int digits) {
  char text[40];
  std::snprintf(text, sizeof(text), "%.*g", digits, x);
  return text;
}

}  // namespace hbf
