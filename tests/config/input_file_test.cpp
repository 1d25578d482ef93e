#include "pneumarm/config/input_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../support/files.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::config {
namespace {

namespace fs = std::filesystem;

std::string ErrorOf(const fs::path& file) {
  try {
    ReadInputFile(file, "test file");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << file << " was read";
  return "";
}

using pneumarm::testing::FreshTempDir;

TEST(InputFile, ReadsARegularFileAndItsLink) {
  const fs::path dir = FreshTempDir("input_file_regular");
  std::ofstream(dir / "a.yaml", std::ios::binary) << "a: 1\n";
  fs::create_symlink(dir / "a.yaml", dir / "link.yaml");
  EXPECT_EQ(ReadInputFile(dir / "a.yaml", "test file"), "a: 1\n");
  EXPECT_EQ(ReadInputFile(dir / "link.yaml", "test file"), "a: 1\n");
}

TEST(InputFile, RefusesWhatIsNotARegularFile) {
  const fs::path dir = FreshTempDir("input_file_special");
  // devices that never end or block, a FIFO that blocks the read, a folder
  for (const char* device : {"/dev/zero", "/dev/urandom", "/dev/null"}) {
    const std::string e = ErrorOf(device);
    EXPECT_NE(e.find(std::string(device) + ": the test file is not a regular file"),
              std::string::npos)
        << e;
  }
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  EXPECT_NE(ErrorOf(dir / "fifo").find("not a regular file"), std::string::npos);
  EXPECT_NE(ErrorOf(dir).find("the test file is a folder"), std::string::npos);
  fs::create_symlink("/dev/zero", dir / "zero.yaml");
  EXPECT_NE(ErrorOf(dir / "zero.yaml").find("not a regular file"), std::string::npos);
  EXPECT_NE(ErrorOf(dir / "missing.yaml").find("no such test file"), std::string::npos);
}

TEST(InputFile, RefusesFilesAboveTheSizeLimit) {
  const fs::path dir = FreshTempDir("input_file_size");
  {
    std::ofstream out(dir / "limit.csv", std::ios::binary);
    out << std::string(kMaxInputFileBytes, 'x');
  }
  EXPECT_EQ(ReadInputFile(dir / "limit.csv", "test file").size(), kMaxInputFileBytes);
  // one byte more: refused before it is read, sparse so it costs no disk
  fs::resize_file(dir / "limit.csv", kMaxInputFileBytes + 1);
  EXPECT_NE(ErrorOf(dir / "limit.csv").find("more than the 16 MiB"), std::string::npos);
  fs::resize_file(dir / "limit.csv", std::uintmax_t{1} << 40);
  EXPECT_NE(ErrorOf(dir / "limit.csv").find("1048576 MiB"), std::string::npos);
}

}  // namespace
}  // namespace pneumarm::config
