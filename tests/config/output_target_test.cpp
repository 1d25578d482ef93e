// What an output flag may replace: only pneumarm's own output folders (holding the
// marker) or empty ones, only files of the output's own kind (or empty ones); the
// spellings that name a folder around the work (".", "..", "", a trailing slash), the
// working folder and the folders of the inputs are refused, each naming the path.

#include "pneumarm/config/output_target.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../support/files.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::config {
namespace {

namespace fs = std::filesystem;
using testing::FreshTempDir;

// the message of the InputError CheckOutputFolder throws, or "" if it accepts
std::string FolderRefusal(const fs::path& target, const std::vector<fs::path>& inputs = {}) {
  try {
    CheckOutputFolder("--out", target, inputs);
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

std::string FileRefusal(const fs::path& target, const OutputFileKind& kind) {
  try {
    CheckOutputFile("--out", target, kind);
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

const OutputFileKind kCsv{"a test CSV", 0, "t,x\n", ""};
const OutputFileKind kMp4{"an MP4 video", 4, "ftyp", ""};

TEST(OutputFolder, TheRefusalNamesTheOptionSoThatAFrontEndCanNameItsFlag) {
  const fs::path dir = FreshTempDir("output_folder_option");
  std::ofstream(dir / "victim") << "a user's notes";
  try {
    CheckOutputFolder("out_dir", dir / "victim", {});
    ADD_FAILURE() << "a user's file was accepted as an output folder";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.option(), "out_dir");
    const std::string quoted = "'" + (dir / "victim").string() + "': is a file";
    EXPECT_EQ(std::string(e.what()).rfind("out_dir " + quoted, 0), 0u) << e.what();
    EXPECT_EQ(e.NamedAs("--out").rfind("--out " + quoted, 0), 0u) << e.NamedAs("--out");
  }
}

TEST(OutputFolder, NothingThereOrAnEmptyFolderOrOneWithTheMarkerMayBeReplaced) {
  const fs::path dir = FreshTempDir("output_folder_ok");
  EXPECT_EQ(FolderRefusal(dir / "new"), "");
  fs::create_directories(dir / "empty");
  EXPECT_EQ(FolderRefusal(dir / "empty"), "");
  fs::create_directories(dir / "earlier_run");
  std::ofstream(dir / "earlier_run" / kOutputMarkerName) << OutputMarkerText("run");
  std::ofstream(dir / "earlier_run" / "log.csv") << "rows";
  EXPECT_EQ(FolderRefusal(dir / "earlier_run"), "");
}

TEST(OutputFolder, WhatPneumarmDidNotWriteIsRefusedNamingThePath) {
  const fs::path dir = FreshTempDir("output_folder_refused");
  // a user's file
  std::ofstream(dir / "victim") << "a user's notes";
  std::string why = FolderRefusal(dir / "victim");
  EXPECT_NE(why.find("--out '" + (dir / "victim").string() + "'"), std::string::npos) << why;
  EXPECT_NE(why.find("is a file"), std::string::npos) << why;
  // a folder someone filled, without the marker
  fs::create_directories(dir / "theirs");
  std::ofstream(dir / "theirs" / "experiment.yaml") << "duration_s: 60\n";
  why = FolderRefusal(dir / "theirs");
  EXPECT_NE(why.find((dir / "theirs").string()), std::string::npos) << why;
  EXPECT_NE(why.find("did not write"), std::string::npos) << why;
  // a marker someone else's file happens to be named like, without pneumarm's text
  fs::create_directories(dir / "lookalike");
  std::ofstream(dir / "lookalike" / kOutputMarkerName) << "something else";
  std::ofstream(dir / "lookalike" / "data") << "x";
  EXPECT_NE(FolderRefusal(dir / "lookalike"), "");
  // a symbolic link, even to an output folder of pneumarm's
  fs::create_directories(dir / "real");
  std::ofstream(dir / "real" / kOutputMarkerName) << OutputMarkerText("run");
  fs::create_directory_symlink(dir / "real", dir / "link");
  EXPECT_NE(FolderRefusal(dir / "link").find("symbolic link"), std::string::npos);
  // a special file
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0644), 0);
  EXPECT_NE(FolderRefusal(dir / "fifo").find("special file"), std::string::npos);
}

TEST(OutputFolder, SpellingsThatNameAFolderAroundTheWorkAreRefused) {
  const fs::path dir = FreshTempDir("output_folder_spelling");
  EXPECT_NE(FolderRefusal("").find("empty path"), std::string::npos);
  EXPECT_NE(FolderRefusal(".").find("'.'"), std::string::npos);
  EXPECT_NE(FolderRefusal("..").find("'..'"), std::string::npos);
  EXPECT_NE(FolderRefusal(dir / "sub" / "..").find("'..'"), std::string::npos);
  EXPECT_NE(FolderRefusal((dir / "out").string() + "/").find("slash"), std::string::npos);
  EXPECT_NE(FolderRefusal("/").find("slash"), std::string::npos);
}

TEST(OutputFolder, TheWorkingFolderAndTheInputsFoldersAreRefused) {
  const fs::path dir = FreshTempDir("output_folder_inputs");
  fs::create_directories(dir / "experiments");
  const fs::path input = dir / "experiments" / "run.yaml";
  std::ofstream(input) << "duration_s: 60\n";
  // is, or contains, the input's folder; also when spelled through "sub/.."
  std::string why = FolderRefusal(dir / "experiments", {input});
  EXPECT_NE(why.find("input " + input.string()), std::string::npos) << why;
  EXPECT_NE(FolderRefusal(dir, {input}), "");
  EXPECT_NE(FolderRefusal(dir / "experiments" / "x" / ".." / "..", {input}), "");
  // an input that is a folder: the folder itself
  EXPECT_NE(FolderRefusal(dir / "experiments", {dir / "experiments"}), "");
  // beside or inside the input's folder is fine
  EXPECT_EQ(FolderRefusal(dir / "out", {input}), "");
  EXPECT_EQ(FolderRefusal(dir / "experiments" / "out", {input}), "");
  // the working folder or a folder around it
  const fs::path before = fs::current_path();
  fs::create_directories(dir / "work" / "here");
  fs::current_path(dir / "work" / "here");
  why = FolderRefusal(dir / "work");
  fs::current_path(before);
  EXPECT_NE(why.find("working folder"), std::string::npos) << why;
}

TEST(OutputFile, NothingThereAnEmptyFileOrOneOfTheKindMayBeReplaced) {
  const fs::path dir = FreshTempDir("output_file_ok");
  EXPECT_EQ(FileRefusal(dir / "new.csv", kCsv), "");
  std::ofstream(dir / "empty.csv");
  EXPECT_EQ(FileRefusal(dir / "empty.csv", kCsv), "");
  std::ofstream(dir / "earlier.csv") << "t,x\n0,1\n";
  EXPECT_EQ(FileRefusal(dir / "earlier.csv", kCsv), "");
  std::ofstream(dir / "clip.mp4", std::ios::binary) << std::string("\0\0\0\x20", 4) << "ftypisom";
  EXPECT_EQ(FileRefusal(dir / "clip.mp4", kMp4), "");
}

TEST(OutputFile, AnotherFileAFolderALinkOrASpecialFileIsRefused) {
  const fs::path dir = FreshTempDir("output_file_refused");
  std::ofstream(dir / "budget.csv") << "month,amount\n";
  std::string why = FileRefusal(dir / "budget.csv", kCsv);
  EXPECT_NE(why.find((dir / "budget.csv").string()), std::string::npos) << why;
  EXPECT_NE(why.find("not a test CSV"), std::string::npos) << why;
  std::ofstream(dir / "short.mp4") << "ft";  // shorter than the signature
  EXPECT_NE(FileRefusal(dir / "short.mp4", kMp4), "");
  fs::create_directories(dir / "folder.csv");
  EXPECT_NE(FileRefusal(dir / "folder.csv", kCsv).find("is a folder"), std::string::npos);
  std::ofstream(dir / "real.csv") << "t,x\n";
  fs::create_symlink(dir / "real.csv", dir / "link.csv");
  EXPECT_NE(FileRefusal(dir / "link.csv", kCsv).find("symbolic link"), std::string::npos);
  EXPECT_NE(FileRefusal("/dev/null", kCsv).find("special file"), std::string::npos);
  EXPECT_NE(FileRefusal("", kCsv).find("empty path"), std::string::npos);
  EXPECT_NE(FileRefusal((dir / "x").string() + "/", kCsv).find("slash"), std::string::npos);
  EXPECT_NE(FileRefusal(dir / "..", kCsv), "");
}

// an output option of a table entry: a folder by CheckOutputFolder, a file by the kind
// its extension picks, named by the entry's flag
TEST(OutputOption, AFolderOrAFileOfTheKindItsExtensionPicks) {
  const fs::path dir = FreshTempDir("output_option");
  const OutputOption folder{"run", "--out", OutputShape::kFolder, {}};
  const OutputFileKind mp4{"an MP4 video", 4, "ftyp", ".mp4"};
  const OutputFileKind png{"a PNG image", 0, "\x89PNG", ".png"};
  const OutputOption file{"render", "--frame-out", OutputShape::kFile, {mp4, png}};
  const auto refusal = [](const OutputOption& o, const fs::path& target) -> std::string {
    try {
      CheckOutput(o, target);
      return "";
    } catch (const OptionError& e) {
      EXPECT_EQ(e.option(), o.flag);
      return e.what();
    }
  };
  EXPECT_EQ(refusal(folder, dir / "new"), "");
  std::ofstream(dir / "clip.mp4", std::ios::binary) << std::string("\0\0\0\x20", 4) << "ftypisom";
  std::ofstream(dir / "still.png", std::ios::binary) << "\x89PNG\r\n";
  EXPECT_NE(refusal(folder, dir / "clip.mp4").find("is a file"), std::string::npos);
  EXPECT_EQ(refusal(file, dir / "clip.mp4"), "");
  EXPECT_EQ(refusal(file, dir / "still.png"), "");
  // the PNG under the video's extension is not a video
  fs::copy_file(dir / "still.png", dir / "still_as.mp4");
  EXPECT_NE(refusal(file, dir / "still_as.mp4").find("not an MP4 video"), std::string::npos);
  EXPECT_NE(refusal(file, dir / "clip.avi").find("written as .mp4 or .png"), std::string::npos);
  for (const std::string& bad : {std::string(""), std::string("."), std::string("/dev/null")}) {
    EXPECT_NE(refusal(file, bad).find("--frame-out"), std::string::npos) << bad;
    EXPECT_NE(refusal(folder, bad).find("--out"), std::string::npos) << bad;
  }
  // a file output without kinds is a defect of the table, not bad input
  EXPECT_THROW(CheckOutput(OutputOption{"x", "--y", OutputShape::kFile, {}}, dir / "z"),
               std::logic_error);
}

TEST(OutputFolder, TheMarkerNamesTheCommandAndTheVersion) {
  const std::string text = OutputMarkerText("reproduce");
  EXPECT_EQ(text.rfind("pneumarm 0.", 0), 0u) << text;
  EXPECT_EQ(text.substr(text.size() - 11), " reproduce\n") << text;
  EXPECT_EQ(text.find('\n'), text.size() - 1) << text;
}

}  // namespace
}  // namespace pneumarm::config
