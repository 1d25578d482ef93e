#include "pneumarm/experiment/atomic_file.hpp"

#include <unistd.h>

#include "pneumarm/config/input_error.hpp"

namespace pneumarm::experiment {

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

void WriteFileAtomically(const std::filesystem::path& target, const std::string& text) {
  AtomicFile file(target);
  file.stream() << text;
  file.Commit();
}

}  // namespace pneumarm::experiment
