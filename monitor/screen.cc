#include "monitor/screen.h"

#include <cinttypes>
#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace hbf {
namespace {

// printf into a std::string.
__attribute__((format(printf, 1, 2))) std::string Format(const char* format,
                                                         ...) {
  char buffer[256];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  return buffer;
}

// `value` with `decimals` decimals, "-" when absent.
std::string Optional(const std::optional<double>& value, int decimals) {
  return value ? Format("%.*f", decimals, *value) : std::string("-");
}

std::string Pad(const std::string& text, int width) {
  if (static_cast<int>(text.size()) >= width) return text;
  return std::string(static_cast<size_t>(width) - text.size(), ' ') + text;
}

const char* MemberState(const MemberRow& row, bool run_ended) {
  if (!row.heard) return "unheard";
  if (!row.alive) return row.state == 3 || run_ended ? "ended" : "LOST";
  switch (row.state) {
    case 0:
      return "joining";
    case 1:
      return "ready";
    case 2:
      return "running";
    case 3:
      return "done";
    default:
      return "?";
  }
}

std::string RunLine(const MonitorView& v) {
  std::string line;
  switch (v.phase) {
    case MonitorView::Phase::kWaiting:
      return "";
    case MonitorView::Phase::kStarting:
      line = "starting (members joining)";
      break;
    case MonitorView::Phase::kRunning:
      line = v.stopping ? "STOPPING at the episode's end (a whole-run set, "
                          "then the run ends)"
                        : "running";
      break;
    case MonitorView::Phase::kEnded:
      line = "RUN ENDED: " + v.end_text;
      break;
  }
  const double percent = v.budget_steps > 0
                             ? 100.0 * static_cast<double>(v.learning_steps) /
                                   static_cast<double>(v.budget_steps)
                             : 0.0;
  line += Format(" | steps %" PRId64 "/%" PRId64 " (%.0f%%)", v.learning_steps,
                 v.budget_steps, percent);
  line += " | " + Optional(v.steps_per_s, 1) + " steps/s";
  line += Format(" | episode %d", v.episodes);
  line += " | last test " + Optional(v.last_test_return, 1);
  if (v.phase == MonitorView::Phase::kRunning) {
    line += " | ETA " + (v.eta_s ? FormatDuration(*v.eta_s) : "-");
  }
  return line;
}

}  // namespace

std::string FormatDuration(double seconds) {
  const int64_t s = static_cast<int64_t>(std::llround(std::max(0.0, seconds)));
  if (s >= 3600)
    return Format("%" PRId64 "h%02" PRId64 "m", s / 3600, (s % 3600) / 60);
  if (s >= 60) return Format("%" PRId64 "m%02" PRId64 "s", s / 60, s % 60);
  return Format("%" PRId64 "s", s);
}

std::vector<std::string> DrawScreen(const MonitorView& v,
                                    const ScreenContext& context) {
  std::vector<std::string> lines;
  if (v.phase == MonitorView::Phase::kWaiting) {
    lines.push_back("hbf-top: waiting for a run on " + context.url +
                    " (no HBF_RUN announcement yet)");
    if (v.ignored > 0) {
      lines.push_back(
          Format("%" PRId64 " messages of other runs ignored", v.ignored));
    }
  } else {
    lines.push_back(Format("hbf-top: run %" PRId64 " | ", v.run_id) + v.env +
                    " | " + v.strategy +
                    Format(" | %d members | ", v.num_members) + context.url);
    lines.push_back(RunLine(v));
    std::string arbiter = "arbiter: ";
    arbiter += !v.arbiter_heard                        ? "unheard"
               : v.arbiter_alive                       ? "alive"
               : v.phase == MonitorView::Phase::kEnded ? "ended"
                                                       : "LOST";
    arbiter +=
        Format(" | step %" PRId64 " | decided %" PRId64 " | missing %" PRId64
               " | invalid %" PRId64 " | safe %" PRId64,
               v.last_step, v.arbiter_decided, v.arbiter_missing,
               v.arbiter_invalid, v.arbiter_safe);
    if (v.silent_s && *v.silent_s > 2.0) {
      arbiter += Format(" | silent %.0f s", *v.silent_s);
    }
    lines.push_back(arbiter);
    lines.push_back("");
    // The header's words end where their columns do.
    std::string header = Pad("member", 6) + Pad("alive", 6) + " state";
    header += std::string(21 - header.size(), ' ');
    header += Pad("lat_us", 7) + Pad("score", 11) + Pad("share", 7) +
              Pad("act", 4) + Pad("upd/step", 9) + Pad("replay", 8) +
              Pad("missing", 8) + Pad("invalid", 8) + Pad("nonfin", 7) +
              Pad("late", 7) + Pad("restarts", 9);
    lines.push_back(header);
    for (const MemberRow& r : v.members) {
      std::string line = Pad(std::to_string(r.member), 6);
      line += Pad(r.alive ? "yes" : "NO", 6) + " ";
      line += MemberState(r, v.phase == MonitorView::Phase::kEnded);
      line = line + std::string(line.size() < 21 ? 21 - line.size() : 1, ' ');
      line += Pad(Optional(r.latency_us, 0), 7);
      line += Pad(r.score ? Format("%.4g", *r.score) : std::string("-"), 11);
      line += Pad(r.active_share ? Format("%.1f%%", 100.0 * *r.active_share)
                                 : std::string("-"),
                  7);
      line += Pad(r.active_now ? "*" : "", 4);
      line += Pad(Optional(r.updates_per_step, 2), 9);
      line += Pad(std::to_string(r.replay_size), 8);
      line += Pad(std::to_string(r.missing), 8);
      line += Pad(std::to_string(r.invalid), 8);
      line += Pad(std::to_string(r.nonfinite), 7);
      line += Pad(std::to_string(r.late), 7);
      line += Pad(r.processes > 1 ? std::to_string(r.processes - 1) : "-", 9);
      if (r.diverged) line += " DIVERGED";
      if (r.heard && !r.waited && v.phase == MonitorView::Phase::kRunning) {
        line += " (not waited for)";
      }
      lines.push_back(line);
    }
    if (!v.problem.empty()) lines.push_back("note: " + v.problem);
  }
  lines.push_back("");
  lines.push_back(
      "q or Ctrl-C quits; hbf-top only listens, it never "
      "publishes");
  for (std::string& line : lines) {
    if (static_cast<int>(line.size()) > context.width) {
      line.resize(static_cast<size_t>(std::max(context.width, 0)));
    }
  }
  return lines;
}

}  // namespace hbf
