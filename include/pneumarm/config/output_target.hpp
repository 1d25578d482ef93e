#pragma once
// What an output (a folder or a file a command writes) may replace. pneumarm replaces
// only what it wrote itself: an output folder carries a marker file naming the command
// and version that wrote it, and a single-file output may replace only a file of its
// own kind (recognised by the bytes every such file starts with). Anything else at the
// path is refused with an OptionError naming the option (the field or flag that gave
// the path) and the path, before any work.
// docs/outputs.md ("What an output flag may replace") states the rules for users.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace pneumarm::config {

// the file inside every output folder pneumarm writes: "pneumarm <version> <command>"
inline constexpr const char* kOutputMarkerName = ".pneumarm-output";

// the marker's text for `command` (one line)
std::string OutputMarkerText(const std::string& command);

// a kind of single-file output, recognised by bytes it holds at a fixed offset
struct OutputFileKind {
  std::string description;  // for messages, e.g. "an MP4 video"
  std::size_t offset = 0;   // where `signature` starts [bytes]
  std::string signature;    // bytes every file of this kind holds there
  std::string extension;    // the file name's ending this kind is written under (".mp4"),
                            // "" for any; see OutputOption::kinds
};

// what an output option names: a folder (checked by CheckOutputFolder) or one file
enum class OutputShape { kFolder, kFile };

// one output option of a command: its command and flag (for messages and for the
// command line that registers it), a folder or a file, and for a file the kinds it may
// replace. Each command's output options are declared once, in one table
// (src/cli/output_options.cpp), which the command line registers the flags from and
// the commands' checks read.
struct OutputOption {
  std::string command;  // e.g. "sweep gather"
  std::string flag;     // e.g. "--out"
  OutputShape shape = OutputShape::kFolder;
  // kFile: what it may replace; when the kinds have extensions, the one whose extension
  // the path ends in (a path ending in none of them is refused)
  std::vector<OutputFileKind> kinds;
};

// throws OptionError (naming the option's flag and `target`) unless `target` may be
// written as `option`'s output: CheckOutputFolder(flag, target, inputs) for a folder,
// CheckOutputFile(flag, target, kind) for a file of the kind its extension picks
void CheckOutput(const OutputOption& option, const std::filesystem::path& target,
                 const std::vector<std::filesystem::path>& inputs = {});

// throws OptionError (naming `option` and `target`) unless `target` may be written as an
// output folder: the path is not empty, has no trailing slash and does not end in "."
// or ".."; it neither is nor contains the working folder or the folder of an input
// (for an input that is a folder, the folder itself); and what is there now, if
// anything, is a folder pneumarm wrote (it holds the marker) or an empty folder, not a
// file, a symbolic link or a folder someone else filled
void CheckOutputFolder(const std::string& option, const std::filesystem::path& target,
                       const std::vector<std::filesystem::path>& inputs);

// the last part of CheckOutputFolder: throws OptionError unless what is at `target` now
// (nothing, an empty folder, a folder holding the marker) may be replaced by a folder
void CheckReplaceableFolder(const std::string& option, const std::filesystem::path& target);

// throws OptionError (naming `option` and `target`) unless `target` may be written as a
// single file of `kind`: the path is not empty and does not end in a slash, "." or
// ".."; and what is there now, if anything, is an empty regular file or a regular file
// of `kind`, not a folder, a symbolic link, a special file (device, FIFO, socket) or
// another file
void CheckOutputFile(const std::string& option, const std::filesystem::path& target,
                     const OutputFileKind& kind);

}  // namespace pneumarm::config
