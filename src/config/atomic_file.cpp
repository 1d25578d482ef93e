#include "pneumarm/config/atomic_file.hpp"

#include <unistd.h>

#include "pneumarm/config/input_error.hpp"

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
  std::filesystem::rename(temp_, target_, ec);
  if (ec) {
    std::filesystem::remove(temp_, ec);
    throw InputError(target_.string() + ": cannot rename the finished file into place");
  }
  committed_ = true;
}

StagingDir::StagingDir(std::filesystem::path target)
    : target_(std::move(target)), temp_(target_.string() + ".tmp-" + std::to_string(::getpid())) {
  std::error_code ec;
  std::filesystem::remove_all(temp_, ec);
  if (!std::filesystem::create_directories(temp_, ec) || ec) {
    throw InputError(target_.string() + ": cannot create the output folder here" +
                     (ec ? " (" + ec.message() + ")" : ""));
  }
}

StagingDir::~StagingDir() {
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove_all(temp_, ec);
  }
}

void StagingDir::Commit() {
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

}  // namespace pneumarm::config
