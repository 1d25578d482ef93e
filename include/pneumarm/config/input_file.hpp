#pragma once
// The one gate every input file passes before it is read (YAML, MJCF, CSV): it must
// exist, be a regular file (not a folder, a device such as /dev/zero, or a FIFO, which
// would never end or block the read) and be at most kMaxInputFileBytes long.

#include <cstdint>
#include <filesystem>
#include <string>

namespace pneumarm::config {

// the largest input file read [bytes]: 16 MiB, far above any configuration, model or
// log this toolkit writes (a 60 s log is about 1 MB); an assumption, not a format limit
inline constexpr std::uintmax_t kMaxInputFileBytes = 16u * 1024u * 1024u;

// throws InputError "<file>: <what> ..." unless `file` is a regular file of at most
// kMaxInputFileBytes; `what` names the kind of file, e.g. "experiment file"
void CheckInputFile(const std::filesystem::path& file, const std::string& what);

// CheckInputFile, then the whole content of the file (binary)
std::string ReadInputFile(const std::filesystem::path& file, const std::string& what);

}  // namespace pneumarm::config
