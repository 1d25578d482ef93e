#pragma once
// Where the model (mjcf/) and the configuration (config/) are found at run time.

#include <filesystem>

namespace pneumarm::config {

// the folder holding mjcf/ and config/: $PNEUMARM_DATA_DIR if set, else the source
// tree this build came from, else the installed share/pneumarm; throws InputError
// when none of them holds mjcf/scene.xml
std::filesystem::path DataDir();

// DataDir() / relative
std::filesystem::path DataPath(const std::filesystem::path& relative);

}  // namespace pneumarm::config
