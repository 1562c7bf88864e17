#include "run/resume_set.h"

#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "common/files.h"
#include "learner/checkpoint.h"

namespace hbf {

namespace {

std::string Numbered(const char* format, int64_t set) {
  char name[64];
  std::snprintf(name, sizeof(name), format, static_cast<long long>(set));
  return name;
}

// Set number of a file named PREFIX.set_NNNNNN.SUFFIX or set_NNNNNN.manifest;
// -1 for any other name.
int64_t SetOf(const std::string& name) {
  const size_t at = name.find("set_");
  if (at == std::string::npos) return -1;
  size_t end = at + 4;
  while (end < name.size() && name[end] >= '0' && name[end] <= '9') ++end;
  if (end == at + 4 || end >= name.size() || name[end] != '.') return -1;
  return std::stoll(name.substr(at + 4, end - at - 4));
}

std::vector<std::string> ListDir(const std::string& dir) {
  std::vector<std::string> names;
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return names;
  while (const dirent* e = ::readdir(d)) names.push_back(e->d_name);
  ::closedir(d);
  return names;
}

void PutU32(std::string* out, uint32_t x) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>(x >> (8 * i)));
}

uint32_t GetU32(const std::string& s, size_t at) {
  uint32_t x = 0;
  for (int i = 0; i < 4; ++i) {
    x |= uint32_t{static_cast<unsigned char>(s[at + static_cast<size_t>(i)])}
         << (8 * i);
  }
  return x;
}

}  // namespace

std::string ResumeDir(const std::string& run_folder) {
  return run_folder + "/" + kResumeFolder;
}
std::string SetStem(int64_t set) { return Numbered("set_%06lld", set); }
std::string SimStateFile(int64_t set) {
  return Numbered("sim.set_%06lld.state", set);
}
std::string ArbiterStateFile(int64_t set) {
  return Numbered("arbiter.set_%06lld.state", set);
}
std::string MemberSetFile(int member, int64_t set) {
  char prefix[32];
  std::snprintf(prefix, sizeof(prefix), "member_%02d.", member);
  return prefix + Numbered("set_%06lld.ckpt", set);
}
std::string ManifestFile(int64_t set) {
  return Numbered("set_%06lld.manifest", set);
}

SetFile DescribeSetFile(const std::string& resume_dir,
                        const std::string& name) {
  const std::string bytes = ReadFile(resume_dir + "/" + name);
  return {name, static_cast<int64_t>(bytes.size()),
          Crc32(bytes.data(), bytes.size())};
}

std::string FormatManifest(const ResumeManifest& m) {
  std::string text =
      "hbf_resume_set " + std::to_string(kResumeFormatVersion) + "\n";
  text += "run_id " + std::to_string(m.run_id) + "\n";
  text += "set " + std::to_string(m.set) + "\n";
  text += "next_step " + std::to_string(m.next_step) + "\n";
  text += "transitions " + std::to_string(m.transitions) + "\n";
  text += "learning_steps " + std::to_string(m.learning_steps) + "\n";
  text += "learning_episodes " + std::to_string(m.learning_episodes) + "\n";
  text += "members";
  for (int member : m.members) text += " " + std::to_string(member);
  text += "\n";
  for (const SetFile& f : m.files) {
    char crc[16];
    std::snprintf(crc, sizeof(crc), "%08x", f.crc32);
    text += "file " + f.name + " " + std::to_string(f.bytes) + " " + crc + "\n";
  }
  return text;
}

ResumeManifest ParseManifest(const std::string& text,
                             const std::string& origin) {
  ResumeManifest m;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  bool versioned = false;
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error("manifest '" + origin + "' line " +
                             std::to_string(number) + ": " + what);
  };
  const auto integer = [&](std::istringstream& in) {
    long long x;
    if (!(in >> x) || x < 0) fail("expected a non-negative integer");
    return static_cast<int64_t>(x);
  };
  while (std::getline(lines, line)) {
    ++number;
    std::istringstream in(line);
    std::string key;
    if (!(in >> key)) continue;
    if (number == 1) {
      if (key != "hbf_resume_set") fail("not a resume set manifest");
      const int64_t version = integer(in);
      if (version != kResumeFormatVersion) {
        fail("format version " + std::to_string(version) +
             ", this build reads " + std::to_string(kResumeFormatVersion));
      }
      versioned = true;
    } else if (key == "run_id") {
      m.run_id = integer(in);
    } else if (key == "set") {
      m.set = integer(in);
    } else if (key == "next_step") {
      m.next_step = integer(in);
    } else if (key == "transitions") {
      m.transitions = integer(in);
    } else if (key == "learning_steps") {
      m.learning_steps = integer(in);
    } else if (key == "learning_episodes") {
      m.learning_episodes = integer(in);
    } else if (key == "members") {
      int member;
      while (in >> member) m.members.push_back(member);
      if (!in.eof()) fail("bad member list");
    } else if (key == "file") {
      SetFile f;
      std::string crc;
      if (!(in >> f.name >> f.bytes >> crc) || f.bytes < 0 || crc.size() != 8 ||
          f.name.find('/') != std::string::npos) {
        fail("expected: file NAME BYTES CRC32");
      }
      f.crc32 = static_cast<uint32_t>(std::stoul(crc, nullptr, 16));
      m.files.push_back(f);
    } else {
      fail("unknown key '" + key + "'");
    }
  }
  if (!versioned) {
    number = 1;
    fail("empty");
  }
  return m;
}

void WriteManifest(const std::string& resume_dir,
                   const ResumeManifest& manifest) {
  WriteFileAtomically(resume_dir + "/" + ManifestFile(manifest.set),
                      FormatManifest(manifest));
}

int64_t NewestMemberPart(const std::string& resume_dir, int member) {
  int64_t newest = -1;
  for (const std::string& name : ListDir(resume_dir)) {
    const int64_t set = SetOf(name);
    if (set >= 0 && name == MemberSetFile(member, set)) {
      newest = std::max(newest, set);
    }
  }
  return newest;
}

NewestSet FindNewestSet(const std::string& run_folder, int member) {
  NewestSet newest;
  const std::string dir = ResumeDir(run_folder);
  std::vector<int64_t> sets;
  for (const std::string& name : ListDir(dir)) {
    if (name.size() > 9 && name.compare(name.size() - 9, 9, ".manifest") == 0 &&
        name.compare(0, 4, "set_") == 0 && SetOf(name) >= 0) {
      sets.push_back(SetOf(name));
    }
  }
  std::sort(sets.rbegin(), sets.rend());
  for (int64_t set : sets) {
    const std::string path = dir + "/" + ManifestFile(set);
    try {
      ResumeManifest m = ParseManifest(ReadFile(path), path);
      if (m.set != set) {
        throw std::runtime_error("manifest '" + path + "' names set " +
                                 std::to_string(m.set));
      }
      if (member >= 0 && std::find(m.members.begin(), m.members.end(),
                                   member) == m.members.end()) {
        continue;  // a set without this member's part
      }
      for (const SetFile& f : m.files) {
        const SetFile found = DescribeSetFile(dir, f.name);
        if (found.bytes != f.bytes || found.crc32 != f.crc32) {
          throw std::runtime_error(
              "set " + std::to_string(set) + ": " + f.name + " differs from " +
              "its manifest (" + std::to_string(found.bytes) + " bytes, " +
              std::to_string(f.bytes) + " listed)");
        }
      }
      newest.found = true;
      newest.manifest = std::move(m);
      return newest;
    } catch (const std::runtime_error& e) {
      newest.refused.push_back(e.what());
    }
  }
  return newest;
}

namespace {

// Removes the files of the sets older than `before` that `keep` does not
// name, manifests first.
void RemoveSets(const std::string& resume_dir, int64_t before,
                const std::vector<int64_t>& keep) {
  std::vector<std::string> names = ListDir(resume_dir);
  std::stable_partition(names.begin(), names.end(), [](const std::string& n) {
    return n.find(".manifest") != std::string::npos;
  });
  for (const std::string& name : names) {
    const int64_t of = SetOf(name);
    if (of >= 0 && of < before &&
        std::find(keep.begin(), keep.end(), of) == keep.end()) {
      ::unlink((resume_dir + "/" + name).c_str());
    }
  }
}

}  // namespace

void PruneSets(const std::string& resume_dir, const ResumeManifest& newest,
               int num_members) {
  std::vector<int> uncovered;  // members without a part in a kept set yet
  for (int m = 0; m < num_members; ++m) {
    if (std::find(newest.members.begin(), newest.members.end(), m) ==
        newest.members.end()) {
      uncovered.push_back(m);
    }
  }
  std::vector<int64_t> older;
  for (const std::string& name : ListDir(resume_dir)) {
    if (name.compare(0, 4, "set_") == 0 && SetOf(name) >= 0 &&
        SetOf(name) < newest.set &&
        name.find(".manifest") != std::string::npos) {
      older.push_back(SetOf(name));
    }
  }
  std::sort(older.rbegin(), older.rend());
  std::vector<int64_t> keep;
  for (int64_t set : older) {
    if (uncovered.empty()) break;
    try {
      const std::string path = resume_dir + "/" + ManifestFile(set);
      const ResumeManifest m = ParseManifest(ReadFile(path), path);
      bool needed = false;
      for (size_t i = 0; i < uncovered.size();) {
        if (std::find(m.members.begin(), m.members.end(), uncovered[i]) !=
            m.members.end()) {
          needed = true;
          uncovered.erase(uncovered.begin() + static_cast<long>(i));
        } else {
          ++i;
        }
      }
      if (needed) keep.push_back(set);
    } catch (const std::runtime_error&) {
      // An unreadable manifest keeps nothing.
    }
  }
  RemoveSets(resume_dir, newest.set, keep);
}

void RemoveSetsBefore(const std::string& resume_dir, int64_t set) {
  RemoveSets(resume_dir, set, {});
}

void RemoveMemberPartsBefore(const std::string& resume_dir, int member,
                             int64_t set) {
  for (const std::string& name : ListDir(resume_dir)) {
    const int64_t of = SetOf(name);
    if (of >= 0 && of < set && name == MemberSetFile(member, of)) {
      ::unlink((resume_dir + "/" + name).c_str());
    }
  }
}

std::string FrameStateFile(const char (&magic)[9], const std::string& payload) {
  std::string bytes(magic, 8);
  PutU32(&bytes, kResumeFormatVersion);
  bytes += payload;
  PutU32(&bytes, Crc32(bytes.data(), bytes.size()));
  return bytes;
}

std::string ReadStateFile(const std::string& path, const char (&magic)[9]) {
  const std::string bytes = ReadFile(path);
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error("state file '" + path + "' refused: " + what);
  };
  if (bytes.size() < 16) fail("too short");
  if (bytes.compare(0, 8, magic, 8) != 0) fail("not a file of this kind");
  if (GetU32(bytes, 8) != kResumeFormatVersion) {
    fail("format version " + std::to_string(GetU32(bytes, 8)) +
         ", this build reads " + std::to_string(kResumeFormatVersion));
  }
  if (GetU32(bytes, bytes.size() - 4) !=
      Crc32(bytes.data(), bytes.size() - 4)) {
    fail("checksum mismatch (damaged)");
  }
  return bytes.substr(12, bytes.size() - 16);
}

}  // namespace hbf
