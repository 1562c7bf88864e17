#include "sim/resume_point.h"

#include <unistd.h>

#include <stdexcept>

#include "common/files.h"
#include "run/run_folder.h"

namespace hbf {

namespace {

bool Exists(const std::string& path) {
  return ::access(path.c_str(), F_OK) == 0;
}

std::string FirstLine(const std::string& text) {
  return text.substr(0, text.find('\n'));
}

// versions.txt without the build's git revision: a resumed run must run
// the same hbf version, MuJoCo and model, but may be a later commit of it.
std::string WithoutRevision(const std::string& versions) {
  std::string out;
  size_t begin = 0;
  while (begin < versions.size()) {
    size_t end = versions.find('\n', begin);
    if (end == std::string::npos) end = versions.size();
    std::string line = versions.substr(begin, end - begin);
    if (line.rfind("hbf ", 0) == 0) line = line.substr(0, line.find(" ("));
    out += line + "\n";
    begin = end + 1;
  }
  return out;
}

}  // namespace

Settings ResumeSettings(const std::string& run_folder,
                        const std::vector<std::string>& overrides) {
  const std::string ini = run_folder + "/config.ini";
  if (!Exists(ini)) {
    throw std::invalid_argument("--resume " + run_folder +
                                ": not a run folder (it has no config.ini)");
  }
  Settings settings = MakeRunSettings();
  settings.ParseIniFile(ini);
  for (size_t i = 0; i < overrides.size(); i += 2) {
    const std::string& option = overrides[i];
    if (option.rfind("--", 0) != 0 || option == "--config" ||
        i + 1 >= overrides.size()) {
      throw ConfigError("--resume: '" + option +
                        "' cannot be given; a resumed run takes its "
                        "configuration from " +
                        ini +
                        " (only --section.key value pairs of the lcm keys)");
    }
    const std::string key = option.substr(2);
    const std::string& value = overrides[i + 1];
    settings.Declaration(key);  // an unknown key is refused here
    if (key.rfind("lcm.", 0) == 0 || key == "run.progress") {
      settings.Set(key, value);
    } else if (settings.Raw(key) != value) {
      throw ConfigError(key + " = " + value + ": a resumed run keeps its " +
                        "configuration, and the run's is '" +
                        settings.Raw(key) + "' (" + ini + ")");
    }
  }
  return settings;
}

ResumePoint FindResumePoint(const std::string& run_folder,
                            const RunConfig& config) {
  const auto refuse = [&](const std::string& why) {
    throw std::invalid_argument("--resume " + run_folder + ": " + why);
  };
  const std::string status = Exists(run_folder + "/status")
                                 ? FirstLine(ReadFile(run_folder + "/status"))
                                 : std::string();
  if (status.rfind("completed", 0) == 0) {
    refuse("the run is complete (status: " + status + "); nothing to resume");
  }
  if (config.external_plant()) {
    refuse(
        "a run with a plant process cannot be resumed yet: the plant "
        "draws its own start states (docs/resume.md)");
  }
  const std::string versions = run_folder + "/versions.txt";
  if (Exists(versions)) {
    const std::string was = WithoutRevision(ReadFile(versions));
    const std::string is =
        WithoutRevision(VersionsText(config.env, config.env_options));
    if (was != is) {
      refuse("the run was started with other versions:\n" + was +
             "this build has:\n" + is);
    }
  }
  NewestSet newest = FindNewestSet(run_folder);
  std::string why_none;
  for (const std::string& r : newest.refused) why_none += "; " + r;
  if (!newest.found) {
    refuse("no complete checkpoint set in " + ResumeDir(run_folder) +
           (why_none.empty() ? std::string(" (run.checkpoint_every_episodes "
                                           "learning episodes had not ended)")
                             : why_none));
  }
  ResumePoint point;
  point.run_folder = run_folder;
  point.manifest = newest.manifest;
  point.passed_over = newest.refused;
  if (point.manifest.run_id != static_cast<int64_t>(config.run_id)) {
    refuse("its set belongs to run " + std::to_string(point.manifest.run_id) +
           ", config.ini names run " + std::to_string(config.run_id));
  }
  try {
    point.state = ReadSimCheckpoint(ResumeDir(run_folder) + "/" +
                                    SimStateFile(point.manifest.set));
  } catch (const std::runtime_error& e) {
    refuse(e.what());
  }
  if (point.state.set != point.manifest.set ||
      point.state.next_step != point.manifest.next_step ||
      point.state.transitions != point.manifest.transitions ||
      static_cast<int>(point.state.decisions.active_count.size()) !=
          config.num_members()) {
    refuse("set " + std::to_string(point.manifest.set) +
           ": hbf-sim's state does not match its manifest");
  }
  return point;
}

}  // namespace hbf
