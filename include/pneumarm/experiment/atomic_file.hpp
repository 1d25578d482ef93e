#pragma once
// Outputs that appear only when complete: written under a temporary name in the same
// folder and renamed over the target at Commit(); removed if never committed.

#include <filesystem>
#include <fstream>

namespace pneumarm::experiment {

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

// writes `text` to `target` atomically
void WriteFileAtomically(const std::filesystem::path& target, const std::string& text);

}  // namespace pneumarm::experiment
