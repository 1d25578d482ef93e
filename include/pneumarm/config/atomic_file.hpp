#pragma once
// Outputs that appear only when complete: written under a temporary name in the same
// folder and renamed over the target at Commit(); removed if never committed.

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace pneumarm::config {

// files a command hands to its output folder beside the outputs its writers make,
// (name, text): how the folder was made (the command line's DIR/set.yaml,
// cli/set_option.hpp). The folder writes them with the rest: a StagingDir when it is
// committed, an in-place folder by WriteRecords once made
using FolderRecords = std::vector<std::pair<std::string, std::string>>;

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
  // `records` are written into it by Commit(), with the outputs
  StagingDir(std::filesystem::path target, std::string option, const std::string& command,
             const std::vector<std::filesystem::path>& inputs, FolderRecords records = {});
  ~StagingDir();
  StagingDir(const StagingDir&) = delete;
  StagingDir& operator=(const StagingDir&) = delete;

  // where to write the outputs until Commit()
  const std::filesystem::path& path() const { return temp_; }
  // writes the records into the staging folder and replaces `target` by it, after
  // checking again that what is there may be replaced; throws InputError if not
  void Commit();

 private:
  std::filesystem::path target_;
  std::string option_;
  FolderRecords records_;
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

// writes each of `records` into the folder `dir`, each atomically (WriteFileAtomically):
// StagingDir::Commit's, and an in-place folder's (MakeOutputFolderInPlace) once made
void WriteRecords(const std::filesystem::path& dir, const FolderRecords& records);

}  // namespace pneumarm::config
