#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hbf {

/// Whole-run checkpoint sets (docs/resume.md). At an episode boundary every
/// process of a run writes its part of set S (S = the episodes finished
/// before it) into `<its run folder>/resume/`:
///   sim.set_S.state          hbf-sim: counters, the environment's start-state
///                            generator, results so far (SimCheckpoint)
///   arbiter.set_S.state      hbf-arbiter: both histories (ArbiterCheckpoint)
///   member_NN.set_S.ckpt     each learner: its agent without the replay
///                            memory (learner/checkpoint.h)
///   transitions.bin          the shared replay record, appended to
///                            (run/transition_record.h)
/// and hbf-sim commits the set by writing `set_S.manifest` last, atomically,
/// with every file's size and CRC-32. A set without a manifest, or with a
/// file that does not match it, is not a set; the previous set is removed
/// only once the next is committed.

/// The folder of the sets inside a run folder.
inline constexpr const char* kResumeFolder = "resume";
/// Version of the manifest and state file formats.
inline constexpr uint32_t kResumeFormatVersion = 1;

std::string ResumeDir(const std::string& run_folder);
/// "set_000040" for set 40.
std::string SetStem(int64_t set);
std::string SimStateFile(int64_t set);
std::string ArbiterStateFile(int64_t set);
std::string MemberSetFile(int member, int64_t set);
std::string ManifestFile(int64_t set);
inline constexpr const char* kTransitionRecordFile = "transitions.bin";

/// A file of a set as the manifest lists it.
struct SetFile {
  std::string name;  // inside the resume folder
  int64_t bytes = 0;
  uint32_t crc32 = 0;
};

/// What a committed set is.
struct ResumeManifest {
  int64_t run_id = 0;
  int64_t set = 0;          // episodes finished before it
  int64_t next_step = 0;    // the first step_t.step after it
  int64_t transitions = 0;  // records of transitions.bin it counts on
  int64_t learning_steps = 0;
  int64_t learning_episodes = 0;
  std::vector<int> members;  // learners that wrote their part
  std::vector<SetFile> files;
};

/// The size and CRC-32 of `name` in `resume_dir`; throws std::runtime_error
/// when it cannot be read.
SetFile DescribeSetFile(const std::string& resume_dir, const std::string& name);

std::string FormatManifest(const ResumeManifest& manifest);
/// Parses FormatManifest's text; throws std::runtime_error naming `origin`
/// and the line at fault.
ResumeManifest ParseManifest(const std::string& text,
                             const std::string& origin);

/// Commits a set: writes its manifest atomically (the last file of a set).
void WriteManifest(const std::string& resume_dir,
                   const ResumeManifest& manifest);

/// The newest committed set of a run folder whose files all match its
/// manifest (with `member` >= 0: the newest that holds that member's
/// part); `refused` says why each newer manifest was passed over.
struct NewestSet {
  bool found = false;
  ResumeManifest manifest;
  std::vector<std::string> refused;
};
NewestSet FindNewestSet(const std::string& run_folder, int member = -1);

/// The highest set number of a part of `member` in `resume_dir`, -1 when
/// it has none: a learner in a folder of its own has its parts there but
/// no manifests (hbf-sim commits the sets in the run folder).
int64_t NewestMemberPart(const std::string& resume_dir, int member);

/// After set `newest` was committed: removes every older set from
/// `resume_dir`, except the newest one holding the part of each of the
/// run's `num_members` members that has none in `newest` (a member lost
/// while it was written restarts from that part). Manifests go first, so
/// that no half set looks whole; errors are ignored (an old set left
/// behind is only disk space).
void PruneSets(const std::string& resume_dir, const ResumeManifest& newest,
               int num_members);

/// Removes the files of every set older than `set` from `resume_dir`, as
/// PruneSets does.
void RemoveSetsBefore(const std::string& resume_dir, int64_t set);

/// Removes `member`'s parts of the sets older than `set`, and nothing else:
/// for a learner keeping a folder of its own, which the other members
/// started by the same run_members.sh share.
void RemoveMemberPartsBefore(const std::string& resume_dir, int member,
                             int64_t set);

/// Frames a state file: 8-byte magic, u32 kResumeFormatVersion, payload,
/// u32 CRC-32 of everything before it.
std::string FrameStateFile(const char (&magic)[9], const std::string& payload);
/// The payload of a framed state file read from `path`; throws
/// std::runtime_error naming the file when it is missing, foreign (magic),
/// of another version or damaged (checksum).
std::string ReadStateFile(const std::string& path, const char (&magic)[9]);

}  // namespace hbf
