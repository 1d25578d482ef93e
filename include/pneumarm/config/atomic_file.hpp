#pragma once
// Outputs that appear only when complete: written under a temporary name in the same
// folder and renamed over the target at Commit(); removed if never committed.

#include <filesystem>
#include <fstream>

namespace pneumarm::config {

class AtomicFile {
 public:
  // opens `<target>.tmp-<pid>` for writing; throws InputError if the folder is not writable
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  // flushes, checks the write, renames to the target; throws InputError on failure
  void Commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  std::ofstream out_;
  bool committed_ = false;
};

// an output folder that appears only when complete: files are written into
// `<target>.tmp-<pid>`, and Commit() puts it in place of `target` (replacing an
// earlier one); removed if never committed
class StagingDir {
 public:
  // creates the staging folder; throws InputError if the parent is not writable
  explicit StagingDir(std::filesystem::path target);
  ~StagingDir();
  StagingDir(const StagingDir&) = delete;
  StagingDir& operator=(const StagingDir&) = delete;

  // where to write the outputs until Commit()
  const std::filesystem::path& path() const { return temp_; }
  void Commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

// writes `text` to `target` atomically
void WriteFileAtomically(const std::filesystem::path& target, const std::string& text);

}  // namespace pneumarm::config
