#include "pneumarm/config/atomic_file.hpp"

#include <unistd.h>

#include "pneumarm/input_error.hpp"
#include "pneumarm/config/output_target.hpp"

namespace pneumarm::config {

AtomicFile::AtomicFile(std::filesystem::path target)
    : target_(std::move(target)),
      temp_(target_.string() + ".tmp-" + std::to_string(::getpid())),
      out_(temp_, std::ios::binary | std::ios::trunc) {
  if (!out_) throw InputError(target_.string() + ": cannot write here");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::Commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  std::error_code ec;
  if (!ok) {
    std::filesystem::remove(temp_, ec);
    throw InputError(target_.string() + ": writing failed (disk full?)");
  }
  const std::filesystem::file_type there = std::filesystem::symlink_status(target_, ec).type();
  if (there != std::filesystem::file_type::not_found &&
      there != std::filesystem::file_type::regular) {
    std::filesystem::remove(temp_, ec);
    throw InputError(target_.string() +
                     ": is a folder, a link or a special file; a file is not put in its place");
  }
  std::filesystem::rename(temp_, target_, ec);
  if (ec) {
    std::filesystem::remove(temp_, ec);
    throw InputError(target_.string() + ": cannot rename the finished file into place");
  }
  committed_ = true;
}

StagingDir::StagingDir(std::filesystem::path target, std::string option, const std::string& command,
                       const std::vector<std::filesystem::path>& inputs, FolderRecords records)
    : target_(std::move(target)),
      option_(std::move(option)),
      records_(std::move(records)),
      temp_(target_.string() + ".tmp-" + std::to_string(::getpid())) {
  CheckOutputFolder(option_, target_, inputs);
  // a staging folder left by an earlier process of the same id goes only if it is ours
  CheckReplaceableFolder(option_, temp_);
  std::error_code ec;
  std::filesystem::remove_all(temp_, ec);
  if (!std::filesystem::create_directories(temp_, ec) || ec) {
    throw InputError(target_.string() + ": cannot create the output folder here" +
                     (ec ? " (" + ec.message() + ")" : ""));
  }
  std::ofstream marker(temp_ / kOutputMarkerName, std::ios::binary | std::ios::trunc);
  marker << OutputMarkerText(command);
  marker.close();
  if (!marker) {
    std::filesystem::remove_all(temp_, ec);
    throw InputError(target_.string() + ": cannot write the output folder's marker here");
  }
}

StagingDir::~StagingDir() {
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove_all(temp_, ec);
  }
}

void StagingDir::Commit() {
  WriteRecords(temp_, records_);
  // what appeared at the target since the start is not replaced unless it is ours
  CheckReplaceableFolder(option_, target_);
  std::error_code ec;
  const std::filesystem::path old = target_.string() + ".old-" + std::to_string(::getpid());
  const bool replacing = std::filesystem::exists(target_, ec);
  if (replacing) {
    std::filesystem::rename(target_, old, ec);
    if (ec)
      throw InputError(target_.string() + ": cannot replace the existing folder (" + ec.message() +
                       ")");
  }
  std::filesystem::rename(temp_, target_, ec);
  if (ec) {
    if (replacing) std::filesystem::rename(old, target_, ec);
    throw InputError(target_.string() + ": cannot move the finished outputs into place");
  }
  committed_ = true;
  if (replacing) std::filesystem::remove_all(old, ec);
}

void WriteFileAtomically(const std::filesystem::path& target, const std::string& text) {
  AtomicFile file(target);
  file.stream() << text;
  file.Commit();
}

void WriteRecords(const std::filesystem::path& dir, const FolderRecords& records) {
  for (const auto& [name, text] : records) WriteFileAtomically(dir / name, text);
}

void MakeOutputFolderInPlace(const std::filesystem::path& target, const std::string& option,
                             const std::string& command,
                             const std::vector<std::filesystem::path>& inputs) {
  namespace fs = std::filesystem;
  CheckOutputFolder(option, target, inputs);
  std::error_code ec;
  if (fs::exists(target / kOutputMarkerName, ec)) return;
  const std::string pid = std::to_string(::getpid());
  if (!fs::exists(target, ec)) {
    // a new folder appears with its marker in it
    const fs::path temp = target.string() + ".tmp-" + pid;
    CheckReplaceableFolder(option, temp);
    fs::remove_all(temp, ec);
    fs::create_directories(temp, ec);
    WriteFileAtomically(temp / kOutputMarkerName, OutputMarkerText(command));
    fs::rename(temp, target, ec);
    if (!ec) return;
    fs::remove_all(temp, ec);  // another process made it meanwhile: checked below
  }
  // an empty folder: the marker is written beside it and renamed into it complete
  CheckReplaceableFolder(option, target);
  if (!fs::is_directory(target, ec)) {
    throw InputError(target.string() + ": cannot create the output folder here");
  }
  if (fs::exists(target / kOutputMarkerName, ec)) return;
  const fs::path marker = target.string() + ".marker-" + pid;
  WriteFileAtomically(marker, OutputMarkerText(command));
  fs::rename(marker, target / kOutputMarkerName, ec);
  if (ec) {
    fs::remove(marker, ec);
    throw InputError(target.string() + ": cannot write the output folder's marker here");
  }
}

}  // namespace pneumarm::config
