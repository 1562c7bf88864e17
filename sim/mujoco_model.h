#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <mujoco/mujoco.h>

namespace hbf {

/// A compiled MuJoCo model loaded from an MJCF file, owned (RAII) and
/// immutable after loading, so one instance can be shared read-only by any
/// number of environments, each with its own MujocoData.
class MujocoModel {
 public:
  /// Loads and compiles the MJCF file at `path`. Throws std::runtime_error
  /// naming the file when it cannot be read or compiled.
  static std::shared_ptr<const MujocoModel> LoadXml(const std::string& path);

  ~MujocoModel();
  MujocoModel(const MujocoModel&) = delete;
  MujocoModel& operator=(const MujocoModel&) = delete;

  const mjModel* get() const { return model_; }
  const mjModel& operator*() const { return *model_; }
  const mjModel* operator->() const { return model_; }

  /// The file the model was loaded from.
  const std::string& Path() const { return path_; }

  /// FNV-1a 64-bit hash of the file's bytes, 16 lower-case hex digits.
  const std::string& Hash() const { return hash_; }

  /// Sum of the body masses, kg.
  double TotalMass() const;

 private:
  MujocoModel(mjModel* model, std::string path, std::string hash);

  mjModel* model_;
  std::string path_;
  std::string hash_;
};

/// Simulation data for one MujocoModel (RAII around mjData). Keeps the model
/// alive.
class MujocoData {
 public:
  explicit MujocoData(std::shared_ptr<const MujocoModel> model);
  ~MujocoData();
  MujocoData(const MujocoData&) = delete;
  MujocoData& operator=(const MujocoData&) = delete;

  mjData* get() { return data_; }
  const mjData* get() const { return data_; }
  mjData* operator->() { return data_; }
  const mjData* operator->() const { return data_; }
  const MujocoModel& model() const { return *model_; }

 private:
  std::shared_ptr<const MujocoModel> model_;
  mjData* data_;
};

/// FNV-1a, 64 bits, of `bytes`.
uint64_t Fnv1a64(const std::string& bytes);

/// FNV-1a 64-bit hash of the bytes of the file at `path`, as 16 lower-case
/// hex digits. Throws std::runtime_error if the file cannot be read.
std::string FileHashHex(const std::string& path);

/// The version of the MuJoCo library linked at run time, e.g. "2.2.2"
/// (from mj_version()).
std::string MujocoVersion();

}  // namespace hbf
