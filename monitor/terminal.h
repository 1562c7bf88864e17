#pragma once

#include <string>
#include <vector>

#include <termios.h>

namespace hbf {

/// The terminal hbf-top draws on. On a terminal: keys are read one at a
/// time without echo (Ctrl-C still raises SIGINT), the cursor is hidden and
/// frames are redrawn in place with ANSI escape codes; the destructor
/// restores the terminal. Elsewhere (a pipe, a file): frames are printed
/// one after another, plain.
class Terminal {
 public:
  Terminal();
  ~Terminal();
  Terminal(const Terminal&) = delete;
  Terminal& operator=(const Terminal&) = delete;

  /// True when stdout is a terminal.
  bool interactive() const { return interactive_; }

  /// The key pressed since the last call, or 0 (never waits).
  char ReadKey();

  /// Columns and rows of the terminal (200 x 1000 when not a terminal).
  int columns() const;
  int rows() const;

  /// Shows `lines` as the new frame.
  void Draw(const std::vector<std::string>& lines);

 private:
  bool interactive_ = false;
  bool keys_ = false;  // stdin is a terminal set to raw keys
  termios saved_{};
};

}  // namespace hbf
