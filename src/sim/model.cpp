#include "pneumarm/sim/model.hpp"

#include <array>
#include <stdexcept>

#include "pneumarm/input_error.hpp"
#include "pneumarm/sim/mjcf_files.hpp"
#include "pneumarm/sim/mujoco_messages.hpp"

namespace pneumarm::sim {

Model Model::LoadXml(const std::filesystem::path& file) { return LoadXml(file, nullptr); }

Model Model::LoadXml(const std::filesystem::path& file, const mjVFS* vfs) {
  CheckMjcfFiles(file);
  InstallMujocoHandlers();
  std::array<char, 1024> error{};
  mjModel* m = mj_loadXML(file.string().c_str(), vfs, error.data(), error.size());
  if (m == nullptr) {
    throw InputError(file.string() + ": MuJoCo cannot compile the model: " + error.data());
  }
  Model model(m, file);
  if (error[0] != '\0') {
    throw InputError(file.string() + ": MuJoCo compiled the model with a warning: " +
                     error.data());
  }
  return model;
}

Model Model::Copy() const {
  mjModel* m = mj_copyModel(nullptr, model_.get());
  if (m == nullptr) throw std::runtime_error("mj_copyModel failed");
  return Model(m, file_);
}

Data::Data(const mjModel* m) : data_(mj_makeData(m)) {
  if (!data_) throw std::runtime_error("mj_makeData failed");
}

int RequireId(const mjModel* m, mjtObj type, const std::string& name, const std::string& origin) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) {
    throw InputError(origin + ": the model has no " + mju_type2Str(type) + " named '" + name +
                     "'");
  }
  return id;
}

}  // namespace pneumarm::sim
