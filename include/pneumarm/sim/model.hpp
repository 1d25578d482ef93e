#pragma once
// Owning handles of MuJoCo's mjModel and mjData: not copyable, movable, freed once.

#include <mujoco/mujoco.h>

#include <filesystem>
#include <memory>
#include <string>

namespace pneumarm::sim {

// a compiled MuJoCo model
class Model {
 public:
  // compiles an MJCF file; throws InputError with MuJoCo's message (file, element,
  // line) if it fails, or if MuJoCo compiles it with a warning
  static Model LoadXml(const std::filesystem::path& file);
  // the same, MuJoCo reading the files `vfs` holds from there instead of from disk (by
  // their names without folders; sim/belt.hpp's edited MJCF)
  static Model LoadXml(const std::filesystem::path& file, const mjVFS* vfs);

  // an independent copy (mj_copyModel), e.g. to edit parameters
  Model Copy() const;

  const mjModel* get() const { return model_.get(); }
  mjModel* mutable_get() { return model_.get(); }
  const std::filesystem::path& file() const { return file_; }

 private:
  struct Deleter {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
  };
  Model(mjModel* m, std::filesystem::path file) : model_(m), file_(std::move(file)) {}

  std::unique_ptr<mjModel, Deleter> model_;
  std::filesystem::path file_;
};

// the state of one simulation of a model; each thread owns its own
class Data {
 public:
  explicit Data(const mjModel* m);

  mjData* get() const { return data_.get(); }

 private:
  struct Deleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };
  std::unique_ptr<mjData, Deleter> data_;
};

// id of a named MuJoCo object, or InputError naming the model file and the object
int RequireId(const mjModel* m, mjtObj type, const std::string& name, const std::string& origin);

}  // namespace pneumarm::sim
