#include "monitor/terminal.h"

#include <poll.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdio>

namespace hbf {
namespace {

void Write(const std::string& text) {
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n =
        write(STDOUT_FILENO, text.data() + done, text.size() - done);
    if (n <= 0) return;  // a closed terminal: nothing more to show
    done += static_cast<size_t>(n);
  }
}

}  // namespace

Terminal::Terminal() : interactive_(isatty(STDOUT_FILENO) == 1) {
  if (isatty(STDIN_FILENO) == 1 && tcgetattr(STDIN_FILENO, &saved_) == 0) {
    termios raw = saved_;
    raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    keys_ = tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
  }
  if (interactive_) Write("\x1b[?25l\x1b[2J");  // hide the cursor, clear
}

Terminal::~Terminal() {
  if (keys_) tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  if (interactive_) Write("\x1b[?25h\n");  // the cursor back
}

char Terminal::ReadKey() {
  if (!keys_) return 0;
  pollfd fd{STDIN_FILENO, POLLIN, 0};
  if (poll(&fd, 1, 0) <= 0 || (fd.revents & POLLIN) == 0) return 0;
  char key = 0;
  return read(STDIN_FILENO, &key, 1) == 1 ? key : 0;
}

int Terminal::columns() const {
  winsize size{};
  if (interactive_ && ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0 &&
      size.ws_col > 0) {
    return size.ws_col;
  }
  return 200;
}

int Terminal::rows() const {
  winsize size{};
  if (interactive_ && ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0 &&
      size.ws_row > 0) {
    return size.ws_row;
  }
  return 1000;
}

void Terminal::Draw(const std::vector<std::string>& lines) {
  std::string frame;
  if (interactive_) {
    frame = "\x1b[H";  // home; each line clears what is left of the old one
    const size_t shown =
        std::min(lines.size(), static_cast<size_t>(std::max(rows() - 1, 1)));
    for (size_t i = 0; i < shown; ++i) frame += lines[i] + "\x1b[K\n";
    frame += "\x1b[J";  // and everything below
  } else {
    for (const std::string& line : lines) frame += line + "\n";
    frame += "\n";
  }
  Write(frame);
}

}  // namespace hbf
