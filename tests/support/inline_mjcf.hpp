#pragma once
// Test helper: an MJCF document held in a string compiled by MuJoCo through a virtual
// file system, and owning handles of the model and data it gives, freed once.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <array>
#include <cstring>
#include <memory>
#include <string>

namespace pneumarm::testing {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// compiles `xml` as the file `name` of a virtual file system; null (and the test failed)
// on a compile error, or with `no_warnings` on any message MuJoCo leaves in its error
// buffer (its warnings)
inline MjModelPtr CompileInlineMjcf(const std::string& xml, const std::string& name = "model.xml",
                                    bool no_warnings = false) {
  auto vfs = std::make_unique<mjVFS>();  // about 2 MB: not on the stack
  mj_defaultVFS(vfs.get());
  mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(xml.size()));
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name.c_str())], xml.data(), xml.size());
  std::array<char, 1000> error{};
  mjModel* m = mj_loadXML(name.c_str(), vfs.get(), error.data(), static_cast<int>(error.size()));
  mj_deleteVFS(vfs.get());
  EXPECT_NE(m, nullptr) << error.data();
  if (no_warnings) {
    EXPECT_STREQ(error.data(), "");
  }
  return MjModelPtr(m);
}

}  // namespace pneumarm::testing
