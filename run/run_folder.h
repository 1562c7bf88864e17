#pragma once

#include <string>
#include <utility>
#include <vector>

#include "sim/env_factory.h"

namespace hbf {

/// The words of config.ini's first line before the configuration files.
inline constexpr const char* kConfigFilesComment = "configuration files:";

/// The files of a run folder that say what the run is and how it stands
/// (docs/running.md): `status` (one line: running, completed, stopped:
/// ..., failed: ...), `config.ini` (the effective configuration) and
/// `versions.txt` (hbf, MuJoCo, the environment and its model). Every file
/// is written atomically: a reader sees the old or the new text, whole.
class RunFolder {
 public:
  /// Creates `path` (and its parents). Throws std::invalid_argument when
  /// it already holds a run (a status file): runs never share a folder.
  explicit RunFolder(std::string path);

  /// The folder of a run being resumed (docs/resume.md), which holds a run
  /// by definition; nothing in it is touched.
  struct Resumed {};
  RunFolder(std::string path, Resumed) : path_(std::move(path)) {}

  const std::string& path() const { return path_; }

  /// Writes the one-line status (e.g. Outcome::status_line()). When the
  /// atomic write fails (a full disk), the status file is overwritten in
  /// place, in the space it already holds, so that it can still say why the
  /// run ended; throws only when that fails too.
  void WriteStatus(const std::string& line) const;
  /// config.ini: the effective configuration, after a comment line that
  /// names the configuration files it came from (`config_files`, those of
  /// --config), for whoever reads the folder later (hbf-plot's captions).
  void WriteConfig(const std::string& effective_ini,
                   const std::vector<std::string>& config_files = {}) const;
  void WriteVersions(const std::string& env, const EnvOptions& options) const;

 private:
  std::string path_;
};

/// The text of versions.txt for a run of environment `env`.
std::string VersionsText(const std::string& env, const EnvOptions& options);

}  // namespace hbf
