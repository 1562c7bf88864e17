#include "sim/mujoco_model.h"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace hbf {
namespace {

std::string ReadFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read model file '" + path + "'");
  return std::string(std::istreambuf_iterator<char>(in),
                     std::istreambuf_iterator<char>());
}

std::string Hex64(uint64_t value) {
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx",
                static_cast<unsigned long long>(value));
  return buf;
}

}  // namespace

uint64_t Fnv1a64(const std::string& bytes) {
  uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char ch : bytes) {
    hash ^= static_cast<unsigned char>(ch);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

std::string FileHashHex(const std::string& path) {
  return Hex64(Fnv1a64(ReadFileBytes(path)));
}

std::string MujocoVersion() {
  const int v = mj_version();  // e.g. 222 for 2.2.2
  return std::to_string(v / 100) + "." + std::to_string(v / 10 % 10) + "." +
         std::to_string(v % 10);
}

std::shared_ptr<const MujocoModel> MujocoModel::LoadXml(
    const std::string& path) {
  // Hash the bytes first: this also reports an unreadable file clearly.
  std::string hash = FileHashHex(path);
  char error[1024] = "";
  mjModel* model = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (model == nullptr) {
    throw std::runtime_error("cannot load MuJoCo model '" + path +
                             "': " + error);
  }
  return std::shared_ptr<const MujocoModel>(
      new MujocoModel(model, path, std::move(hash)));
}

MujocoModel::MujocoModel(mjModel* model, std::string path, std::string hash)
    : model_(model), path_(std::move(path)), hash_(std::move(hash)) {}

MujocoModel::~MujocoModel() { mj_deleteModel(model_); }

double MujocoModel::TotalMass() const {
  double total = 0;
  for (int b = 0; b < model_->nbody; ++b) total += model_->body_mass[b];
  return total;
}

MujocoData::MujocoData(std::shared_ptr<const MujocoModel> model)
    : model_(std::move(model)), data_(mj_makeData(model_->get())) {
  if (data_ == nullptr) {
    throw std::runtime_error("cannot allocate MuJoCo data for '" +
                             model_->Path() + "'");
  }
}

MujocoData::~MujocoData() { mj_deleteData(data_); }

}  // namespace hbf
