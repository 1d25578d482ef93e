#pragma once
// Outputs that appear only when complete: written under a temporary name in the same
// folder and renamed over the target at Commit(); removed if never committed.

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace pneumarm::config {

class AtomicFile {
 public:
  // opens `<target>.tmp-<pid>` for writing; throws InputError if the folder is not writable
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  // flushes, checks the write, renames to the target; throws InputError on failure, and
  // when the target has become a folder, a link or a special file (never replaced)
  void Commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  std::ofstream out_;
  bool committed_ = false;
};

// an output folder that appears only when complete: files are written into
// `<target>.tmp-<pid>`, and Commit() puts it in place of `target` (replacing an
// earlier output folder of pneumarm's); removed if never committed. The folder holds
// the marker of output_target.hpp naming `command`.
class StagingDir {
 public:
  // checks `target` by CheckOutputFolder(option, target, inputs), creates the staging
  // folder with the marker in it; throws InputError if refused or the parent is not
  // writable. `option`: the field or flag that gave `target`, for messages
  StagingDir(std::filesystem::path target, std::string option, const std::string& command,
             const std::vector<std::filesystem::path>& inputs);
  ~StagingDir();
  StagingDir(const StagingDir&) = delete;
  StagingDir& operator=(const StagingDir&) = delete;

  // where to write the outputs until Commit()
  const std::filesystem::path& path() const { return temp_; }
  // replaces `target` by the staging folder, after checking again that what is there
  // may be replaced; throws InputError if not
  void Commit();

 private:
  std::filesystem::path target_;
  std::string option_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

// an output folder filled in place over time (a Slurm job's folder, which its tasks
// fill): checks `target` by CheckOutputFolder(option, target, inputs) and, unless it
// holds the marker already, makes it hold the marker naming `command` (creating the
// folder if there is none). The folder is never seen without the marker but empty:
// a new one is created under a temporary name and renamed, and the marker of an empty
// one is renamed into it complete. Throws InputError if refused or not writable.
void MakeOutputFolderInPlace(const std::filesystem::path& target, const std::string& option,
                             const std::string& command,
                             const std::vector<std::filesystem::path>& inputs);

// writes `text` to `target` atomically
void WriteFileAtomically(const std::filesystem::path& target, const std::string& text);

}  // namespace pneumarm::config
