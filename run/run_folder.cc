#include "run/run_folder.h"

#include <sys/stat.h>

#include <stdexcept>
#include <utility>

#include "common/files.h"
#include "common/version.h"
#include "sim/half_cheetah.h"
#include "sim/mujoco_model.h"

namespace hbf {

namespace {

bool FileExists(const std::string& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0;
}

}  // namespace

RunFolder::RunFolder(std::string path) : path_(std::move(path)) {
  MakeDirectories(path_);
  if (FileExists(path_ + "/status")) {
    throw std::invalid_argument("run folder '" + path_ +
                                "' already holds a run (it has a status "
                                "file); choose another run.out");
  }
}

void RunFolder::WriteStatus(const std::string& line) const {
  const std::string path = path_ + "/status";
  try {
    WriteFileAtomically(path, line + "\n");
  } catch (const std::runtime_error& atomic) {
    if (!FileExists(path)) throw;
    try {
      OverwriteFileInPlace(path, line + "\n");
    } catch (const std::runtime_error&) {
      throw atomic;
    }
  }
}

void RunFolder::WriteConfig(
    const std::string& effective_ini,
    const std::vector<std::string>& config_files) const {
  std::string header;
  if (!config_files.empty()) {
    header = "# " + std::string(kConfigFilesComment);
    for (const std::string& file : config_files) {
      // One line, whatever the path holds.
      std::string name = file;
      for (char& c : name) {
        if (static_cast<unsigned char>(c) < 0x20) c = '?';
      }
      header += " " + name;
    }
    header += " (then the command line's keys)\n";
  }
  WriteFileAtomically(path_ + "/config.ini", header + effective_ini);
}

void RunFolder::WriteVersions(const std::string& env,
                              const EnvOptions& options) const {
  WriteFileAtomically(path_ + "/versions.txt", VersionsText(env, options));
}

std::string VersionsText(const std::string& env, const EnvOptions& options) {
  std::string versions;
  versions +=
      "hbf " + std::string(kHbfVersion) + " (" + kHbfGitRevision + ")\n";
  versions += "mujoco " + MujocoVersion() + "\n";
  versions += "env " + env + "\n";
  if (env == "half_cheetah") {
    const std::string model =
        ResolveHalfCheetahModelPath(options.half_cheetah_model);
    versions += "half_cheetah_model " + model + "\n";
    versions += "half_cheetah_model_fnv1a64 " + FileHashHex(model) + "\n";
  }
  versions +=
      "grl_compat " + std::string(options.grl_compat ? "true" : "false") + "\n";
  return versions;
}

}  // namespace hbf
