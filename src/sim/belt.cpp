#include "pneumarm/sim/belt.hpp"

#include <tinyxml2.h>

#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "pneumarm/input_error.hpp"
#include "pneumarm/sim/arm_layout.hpp"
#include "pneumarm/sim/mjcf_files.hpp"

namespace pneumarm::sim {
namespace {

namespace fs = std::filesystem;

struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

// the element <joint name="joint1"> (depth first), or null
tinyxml2::XMLElement* FindJoint1(tinyxml2::XMLElement* e) {
  for (; e != nullptr; e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (std::strcmp(e->Name(), "joint") == 0 && name != nullptr &&
        std::strcmp(name, "joint1") == 0) {
      return e;
    }
    if (tinyxml2::XMLElement* found = FindJoint1(e->FirstChildElement())) return found;
  }
  return nullptr;
}

// inserts "0" after the first value of a keyframe's qpos or qvel (joint1 is the tree's
// first joint, a hinge: its qpos and dof addresses are 0, the belt's 1); false if absent
bool InsertBeltValue(tinyxml2::XMLElement* key, const char* attribute) {
  const char* text = key->Attribute(attribute);
  if (text == nullptr) return false;
  std::istringstream in(text);
  std::vector<std::string> values;
  for (std::string v; in >> v;) values.push_back(v);
  if (values.empty()) return false;
  std::string out = values[0] + " 0";
  for (std::size_t i = 1; i < values.size(); ++i) out += " " + values[i];
  key->SetAttribute(attribute, out.c_str());
  return true;
}

// gives every <key> below `e` the belt joint's value; true if any changed
bool ExtendKeyframes(tinyxml2::XMLElement* e) {
  bool changed = false;
  for (; e != nullptr; e = e->NextSiblingElement()) {
    if (std::strcmp(e->Name(), "key") == 0) {
      changed |= InsertBeltValue(e, "qpos");
      changed |= InsertBeltValue(e, "qvel");
    }
    changed |= ExtendKeyframes(e->FirstChildElement());
  }
  return changed;
}

// the hinge of the belt, right after joint1 in its body, about the same axis through
// the same point; stiffness and damping are written into the compiled model
void InsertBeltJoint(tinyxml2::XMLElement* joint1, const mjModel* rigid, int joint1_id) {
  tinyxml2::XMLElement* belt = joint1->GetDocument()->NewElement("joint");
  const mjtNum* pos = rigid->jnt_pos + 3 * joint1_id;
  std::ostringstream at;
  at.precision(17);
  at << pos[0] << ' ' << pos[1] << ' ' << pos[2];
  belt->SetAttribute("name", kBeltJoint);
  belt->SetAttribute("type", "hinge");
  belt->SetAttribute("pos", at.str().c_str());
  belt->SetAttribute("axis", "0 0 1");
  belt->SetAttribute("limited", "false");
  belt->SetAttribute("ref", "0");
  belt->SetAttribute("springref", "0");
  belt->SetAttribute("stiffness", "0");
  belt->SetAttribute("damping", "0");
  belt->SetAttribute("armature", "0");
  belt->SetAttribute("frictionloss", "0");
  joint1->Parent()->InsertAfterChild(joint1, belt);
}

}  // namespace

Model LoadArmModel(const fs::path& mjcf, const BeltParams& belt) {
  if (belt.model == BeltModel::kRigid) return Model::LoadXml(mjcf);
  const std::string origin = mjcf.string();
  // the rigid model first: every check of the arm, joint1's frame and R_p
  const Model rigid = Model::LoadXml(mjcf);
  const ArmLayout layout = ReadArmLayout(rigid.get(), origin);
  if (mj_name2id(rigid.get(), mjOBJ_JOINT, kBeltJoint) >= 0) {
    throw InputError(origin + ": belt model flexible adds a joint named '" +
                     std::string(kBeltJoint) + "', and the model already has one");
  }

  // the edited files: the one declaring joint1, and those holding keyframes
  struct Edited {
    fs::path file;
    std::string text;
  };
  std::vector<Edited> edited;
  const std::vector<fs::path> files = CheckMjcfFiles(mjcf);
  int joints_found = 0;
  for (const fs::path& file : files) {
    tinyxml2::XMLDocument doc;
    if (doc.LoadFile(file.string().c_str()) != tinyxml2::XML_SUCCESS) continue;  // not XML
    bool changed = false;
    if (tinyxml2::XMLElement* joint1 = FindJoint1(doc.RootElement())) {
      InsertBeltJoint(joint1, rigid.get(), layout.joint_id[0]);
      ++joints_found;
      changed = true;
    }
    changed |= ExtendKeyframes(doc.RootElement());
    if (!changed) continue;
    tinyxml2::XMLPrinter printer;
    doc.Print(&printer);
    edited.push_back({file, printer.CStr()});
  }
  if (joints_found != 1) {
    throw InputError(origin + ": belt model flexible needs the element <joint name=\"joint1\"> " +
                     "in exactly one of the model's files, found " + std::to_string(joints_found));
  }

  // MuJoCo's virtual file system names a file by its name without folders: an edited
  // file shadows every file of the same name
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  for (const Edited& e : edited) {
    for (const fs::path& other : files) {
      if (other.filename() == e.file.filename() &&
          fs::weakly_canonical(other) != fs::weakly_canonical(e.file)) {
        throw InputError(origin + ": belt model flexible edits " + e.file.string() +
                         ", whose name the model's file " + other.string() + " shares");
      }
    }
    const std::string name = e.file.filename().string();
    if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(e.text.size())) != 0) {
      throw InputError(origin + ": belt model flexible cannot stage the edited " + name);
    }
    const int id = mj_findFileVFS(vfs.get(), name.c_str());
    std::memcpy(vfs->filedata[id], e.text.data(), e.text.size());
  }
  Model model = Model::LoadXml(mjcf, vfs.get());

  // the belt reflected to the pulley: torque = R_p * (k * R_p * angle)
  mjModel* m = model.mutable_get();
  const int id = BeltJointId(m);
  const double r2 = layout.pulley_radius_m * layout.pulley_radius_m;
  m->jnt_stiffness[id] = belt.stiffness_n_per_m * r2;
  m->dof_damping[m->jnt_dofadr[id]] = belt.damping_n_s_per_m * r2;
  return model;
}

int BeltJointId(const mjModel* m) { return mj_name2id(m, mjOBJ_JOINT, kBeltJoint); }

}  // namespace pneumarm::sim
