#pragma once
// Still images as PNG, through libavcodec's PNG encoder.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "pneumarm/render/offscreen_renderer.hpp"

namespace pneumarm::render {

// the PNG file's bytes for `image` (8-bit RGB, no alpha)
std::vector<std::uint8_t> EncodePng(const Image& image);

// writes `image` to `file` through a temporary name renamed when complete; throws
// InputError if the folder is not writable
void WritePng(const std::filesystem::path& file, const Image& image);

}  // namespace pneumarm::render
