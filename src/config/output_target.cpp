#include "pneumarm/config/output_target.hpp"

#include <unistd.h>

#include <fstream>
#include <stdexcept>

#include "pneumarm/input_error.hpp"

namespace pneumarm::config {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Refuse(const std::string& option, const fs::path& target,
                         const std::string& why) {
  throw OptionError("", option, "'" + target.string() + "': " + why);
}

// the path's own spelling: not empty, no trailing slash, not "." or ".."
void CheckSpelling(const std::string& option, const fs::path& target, const std::string& what) {
  const std::string text = target.string();
  if (text.empty()) throw OptionError("", option, "is empty: an empty path names no " + what);
  if (text.back() == '/') {
    Refuse(option, target, "ends with a slash; name the " + what + " without it");
  }
  const fs::path name = target.filename();
  if (name == "." || name == "..") {
    Refuse(option, target,
           "names a folder by '" + name.string() + "'; name the " + what + " itself");
  }
}

// the absolute path with "." and ".." and the symbolic links of its existing part resolved
fs::path Resolved(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::absolute(p).lexically_normal() : r;
}

// whether `inner` is `outer` or lies inside it (both resolved)
bool IsWithin(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

// the first bytes of `file`, up to `count`
std::string Head(const fs::path& file, std::size_t count) {
  std::ifstream in(file, std::ios::binary);
  std::string bytes(count, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(count));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  return bytes;
}

bool HoldsMarker(const fs::path& folder) {
  std::error_code ec;
  const fs::path marker = folder / kOutputMarkerName;
  return fs::is_regular_file(fs::symlink_status(marker, ec)) && Head(marker, 9) == "pneumarm ";
}

}  // namespace

std::string OutputMarkerText(const std::string& command) {
  return "pneumarm " PNEUMARM_VERSION " " + command + "\n";
}

void CheckReplaceableFolder(const std::string& option, const fs::path& target) {
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(target, ec);
  if (status.type() == fs::file_type::not_found) return;
  if (ec) Refuse(option, target, "cannot be examined (" + ec.message() + ")");
  switch (status.type()) {
    case fs::file_type::directory:
      if (HoldsMarker(target) || fs::is_empty(target, ec)) return;
      Refuse(option, target,
             std::string("is a folder pneumarm did not write (it is not empty and holds no ") +
                 kOutputMarkerName +
                 "); pneumarm replaces only its own output folders: choose another path or "
                 "remove this folder yourself");
    case fs::file_type::symlink:
      Refuse(option, target, "is a symbolic link; pneumarm does not replace links: name a folder");
    case fs::file_type::regular:
      Refuse(option, target, "is a file, not an output folder; pneumarm does not replace it");
    default:
      Refuse(option, target, "is a special file (device, FIFO or socket), not an output folder");
  }
}

void CheckOutputFolder(const std::string& option, const fs::path& target,
                       const std::vector<fs::path>& inputs) {
  CheckSpelling(option, target, "output folder");
  const fs::path where = Resolved(target);
  std::error_code ec;
  const fs::path working = fs::current_path(ec);
  if (!ec && IsWithin(Resolved(working), where)) {
    Refuse(option, target, "is or contains the working folder " + working.string());
  }
  for (const fs::path& input : inputs) {
    if (input.empty()) continue;
    const fs::path folder =
        fs::is_directory(input, ec) ? input : (input.has_parent_path() ? input.parent_path() : ".");
    if (IsWithin(Resolved(folder), where)) {
      Refuse(option, target, "is or contains the folder of the input " + input.string());
    }
  }
  CheckReplaceableFolder(option, target);
}

void CheckOutputFile(const std::string& option, const fs::path& target,
                     const OutputFileKind& kind) {
  CheckSpelling(option, target, "output file");
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(target, ec);
  switch (status.type()) {
    case fs::file_type::not_found:
      return;
    case fs::file_type::regular: {
      if (fs::file_size(target, ec) == 0 && !ec) return;
      const std::string head = Head(target, kind.offset + kind.signature.size());
      if (head.size() == kind.offset + kind.signature.size() &&
          head.compare(kind.offset, kind.signature.size(), kind.signature) == 0) {
        return;
      }
      Refuse(option, target,
             "is a file that is not " + kind.description +
                 "; pneumarm replaces only its own kind of output: choose another path or "
                 "remove this file yourself");
    }
    case fs::file_type::directory:
      Refuse(option, target, "is a folder; the output is " + kind.description);
    case fs::file_type::symlink:
      Refuse(option, target, "is a symbolic link; pneumarm does not replace links");
    default:
      if (ec) Refuse(option, target, "cannot be examined (" + ec.message() + ")");
      Refuse(option, target,
             "is a special file (device, FIFO or socket); the output is " + kind.description);
  }
}

void CheckOutput(const OutputOption& option, const fs::path& target,
                 const std::vector<fs::path>& inputs) {
  if (option.shape == OutputShape::kFolder) {
    CheckOutputFolder(option.flag, target, inputs);
    return;
  }
  if (option.kinds.empty()) {
    throw std::logic_error(option.command + " " + option.flag + ": a file output without kinds");
  }
  std::string endings;
  for (const OutputFileKind& kind : option.kinds) {
    if (kind.extension.empty() || target.extension() == kind.extension) {
      CheckOutputFile(option.flag, target, kind);
      return;
    }
    endings += (endings.empty() ? "" : " or ") + kind.extension;
  }
  CheckSpelling(option.flag, target, "output file");
  Refuse(option.flag, target, "is written as " + endings);
}

}  // namespace pneumarm::config
