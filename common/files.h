#pragma once

#include <sys/types.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace hbf {

/// Creates `path` and its parents. Throws std::runtime_error on failure.
void MakeDirectories(const std::string& path);

/// Whether `a` and `b` name the same existing folder (the same inode);
/// false when either cannot be read.
bool SameFolder(const std::string& a, const std::string& b);

/// Reads a whole file. Throws std::runtime_error naming the file on failure.
std::string ReadFile(const std::string& path);

/// Writes `contents` to `path` atomically: a temporary file in the same
/// folder, flushed to disk, then renamed over `path`. A crash leaves either
/// the old file or the new one, never a torn one. On any failure the
/// temporary file is removed and the std::runtime_error names `path` and
/// the errno text (e.g. "cannot write 'x': No space left on device").
void WriteFileAtomically(const std::string& path, const std::string& contents);

/// Rewrites the existing file `path` in place (no temporary file, no
/// rename), for a short text that fits in the space the file already holds:
/// the fallback when WriteFileAtomically fails because the disk is full.
/// Not atomic. Throws std::runtime_error naming the file on failure.
void OverwriteFileInPlace(const std::string& path, const std::string& contents);

/// Cuts the CSV file `path` back to the rows whose integer in `column`
/// is below `limit` (a resumed run's rows after its checkpoint set), and
/// drops a last line cut off by a crash; rewritten atomically. A missing
/// file is left missing. Returns the rows removed. Throws
/// std::runtime_error naming the file when it has no such column or a row
/// whose cell is not an integer.
int64_t CutCsvRows(const std::string& path, const std::string& column,
                   int64_t limit);
/// The same for a file whose rows have no such column: keeps its first
/// `rows` rows.
int64_t KeepCsvRows(const std::string& path, int64_t rows);

/// A CSV file written row by row and flushed after every row, so a crash
/// loses nothing already written. A reader only ever sees whole rows: each
/// row goes out in one write, and a row that cannot be written whole (a
/// full disk) is cut off again before WriteRow throws.
class CsvWriter {
 public:
  enum class Mode {
    kTruncate,  // start a new file
    kAppend,    // keep the rows of a file with the same header (a restarted
                // writer); a file with another header is started anew
  };

  /// Creates (truncates) `path` and writes `header`, or in kAppend mode
  /// keeps its rows when its first line is `header` (a last line cut off by
  /// a crash is dropped). Throws on failure.
  CsvWriter(const std::string& path, const std::vector<std::string>& header,
            Mode mode = Mode::kTruncate);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// Writes one row of already formatted cells. Throws std::runtime_error
  /// naming the file and the errno text when it cannot be written whole; the
  /// file then ends with the last whole row.
  void WriteRow(const std::vector<std::string>& cells);

  /// Writes several rows with one write (a real-time loop's per-step rows,
  /// written between episodes); throws as WriteRow() does, and the file
  /// then ends with the last whole row written before this call.
  void WriteRows(const std::vector<std::vector<std::string>>& rows);

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  size_t columns_ = 0;
  off_t size_ = 0;  // the end of the last whole row
};

/// Formats a double so that it reads back to the same value.
std::string FormatExact(double x);

/// Formats a double with `digits` significant digits.
std::string FormatShort(double x, int digits = 6);

}  // namespace hbf
