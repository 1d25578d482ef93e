#pragma once
// The Steiner parameters as a small YAML file, exported once from the MJCF
// (`pneumarm inertia --export-steiner FILE`), so that a controller computes the PPVA's
// schedule without MuJoCo (config/steiner.yaml; a test holds it against the model).

#include <filesystem>
#include <string>

#include "pneumarm/inertia/steiner_model.hpp"

namespace pneumarm::inertia {

// the YAML text of `params`; `source` (the MJCF it came from) goes into its header
std::string SteinerYaml(const SteinerParams& params, const std::string& source);

// reads a file written from SteinerYaml; throws InputError naming the file and key
SteinerParams ReadSteinerFile(const std::filesystem::path& file);

}  // namespace pneumarm::inertia
