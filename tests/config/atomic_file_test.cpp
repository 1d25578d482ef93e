// Outputs that appear only when complete: a file or a folder is written under a
// temporary name and renamed into place at Commit(); nothing is left behind otherwise,
// and a place that cannot be written is a clear InputError.

#include "pneumarm/config/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "../support/files.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/config/output_target.hpp"

namespace pneumarm::config {
namespace {

namespace fs = std::filesystem;
using testing::FreshTempDir;
using testing::ReadText;

// the names in `dir`, sorted, one per line
std::string Listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  std::string out;
  for (const std::string& n : names) out += n + "\n";
  return out;
}

std::string TempName(const fs::path& target) {
  return target.string() + ".tmp-" + std::to_string(::getpid());
}

TEST(AtomicFile, TheTargetAppearsOnlyCompleteAtCommit) {
  const fs::path dir = FreshTempDir("atomic_commit");
  const fs::path target = dir / "out.txt";
  {
    AtomicFile file(target);
    file.stream() << "first half ";
    file.stream().flush();
    // while it is written, only the temporary name exists
    EXPECT_FALSE(fs::exists(target));
    EXPECT_TRUE(fs::exists(TempName(target)));
    file.stream() << "second half";
    file.Commit();
  }
  EXPECT_EQ(ReadText(target), "first half second half");
  EXPECT_EQ(Listing(dir), "out.txt\n");  // no temporary file left
}

TEST(AtomicFile, AnUncommittedFileLeavesNothingAndKeepsTheOldTarget) {
  const fs::path dir = FreshTempDir("atomic_abandon");
  const fs::path target = dir / "out.txt";
  std::ofstream(target) << "earlier run";
  {
    AtomicFile file(target);
    file.stream() << "half of a new one";
  }  // e.g. an exception before Commit()
  EXPECT_EQ(ReadText(target), "earlier run");
  EXPECT_EQ(Listing(dir), "out.txt\n");
  // committed, the new content replaces the old
  WriteFileAtomically(target, "new run");
  EXPECT_EQ(ReadText(target), "new run");
  EXPECT_EQ(Listing(dir), "out.txt\n");
}

TEST(AtomicFile, AnUnwritableFolderIsAClearInputError) {
  // a path below a regular file cannot be created, even by root
  const fs::path dir = FreshTempDir("atomic_unwritable");
  std::ofstream(dir / "a_file") << "x";
  const fs::path target = dir / "a_file" / "out.txt";
  try {
    AtomicFile file(target);
    FAIL() << "writing below a file must fail";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), target.string() + ": cannot write here");
  }
  EXPECT_THROW(WriteFileAtomically("/nonexistent/folder/out.txt", "x"), InputError);
  EXPECT_EQ(Listing(dir), "a_file\n");
}

TEST(AtomicFile, ACommitThatCannotRenameIsAnInputErrorAndLeavesNoTemporary) {
  // the target is a non-empty folder: a file cannot be renamed over it
  const fs::path dir = FreshTempDir("atomic_rename_fails");
  const fs::path target = dir / "taken";
  fs::create_directories(target / "inside");
  AtomicFile file(target);
  file.stream() << "content";
  try {
    file.Commit();
    FAIL() << "renaming over a folder must fail";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(Listing(dir), "taken\n");
  EXPECT_TRUE(fs::is_directory(target / "inside"));
}

TEST(AtomicFile, ASpecialFileIsNeverReplaced) {
  const fs::path dir = FreshTempDir("atomic_special");
  const fs::path fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  {
    AtomicFile file(fifo);
    file.stream() << "content";
    EXPECT_THROW(file.Commit(), InputError);
  }
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(Listing(dir), "pipe\n");
}

TEST(StagingDir, TheFolderIsRenamedIntoPlaceAtCommit) {
  const fs::path dir = FreshTempDir("staging_commit");
  const fs::path target = dir / "outputs";
  StagingDir staging(target, "out", "run", {});
  EXPECT_EQ(staging.path().string(), TempName(target));
  EXPECT_TRUE(fs::is_directory(staging.path()));
  std::ofstream(staging.path() / "log.csv") << "rows";
  fs::create_directories(staging.path() / "runs");
  EXPECT_FALSE(fs::exists(target));  // nothing at the target until complete
  staging.Commit();
  EXPECT_EQ(ReadText(target / "log.csv"), "rows");
  EXPECT_TRUE(fs::is_directory(target / "runs"));
  EXPECT_EQ(Listing(dir), "outputs\n");
  // the marker names the command that wrote the folder
  EXPECT_EQ(ReadText(target / kOutputMarkerName), OutputMarkerText("run"));
}

TEST(StagingDir, CommitReplacesAnEarlierOutputFolderWhole) {
  const fs::path dir = FreshTempDir("staging_replace");
  const fs::path target = dir / "outputs";
  {
    StagingDir earlier(target, "out", "run", {});
    std::ofstream(earlier.path() / "stale.csv") << "from an earlier run";
    earlier.Commit();
  }
  {
    StagingDir staging(target, "out", "reproduce", {});
    std::ofstream(staging.path() / "fresh.csv") << "this run";
    staging.Commit();
  }
  // the earlier run's files are gone
  EXPECT_EQ(Listing(target), std::string(kOutputMarkerName) + "\nfresh.csv\n");
  EXPECT_EQ(Listing(dir), "outputs\n");       // and so is the folder they were moved to
}

TEST(StagingDir, AnUncommittedFolderIsRemovedAndTheEarlierOneKept) {
  const fs::path dir = FreshTempDir("staging_abandon");
  const fs::path target = dir / "outputs";
  fs::create_directories(target);
  std::ofstream(target / kOutputMarkerName) << OutputMarkerText("run");
  std::ofstream(target / "earlier.csv") << "kept";
  {
    StagingDir staging(target, "out", "run", {});
    std::ofstream(staging.path() / "partial.csv") << "half";
  }
  EXPECT_EQ(Listing(dir), "outputs\n");
  EXPECT_EQ(Listing(target), std::string(kOutputMarkerName) + "\nearlier.csv\n");
}

TEST(StagingDir, WhatPneumarmDidNotWriteIsRefusedBeforeAnythingIsMade) {
  const fs::path dir = FreshTempDir("staging_refused");
  std::ofstream(dir / "victim") << "a user's file";
  fs::create_directories(dir / "theirs");
  std::ofstream(dir / "theirs" / "experiment.yaml") << "duration_s: 60\n";
  EXPECT_THROW(StagingDir(dir / "victim", "out", "run", {}), InputError);
  EXPECT_THROW(StagingDir(dir / "theirs", "out", "run", {}), InputError);
  // an output folder around an input's folder
  EXPECT_THROW(StagingDir(dir, "out", "run", {dir / "theirs" / "experiment.yaml"}), InputError);
  EXPECT_EQ(Listing(dir), "theirs\nvictim\n");  // no staging folder either
  EXPECT_EQ(ReadText(dir / "victim"), "a user's file");
  EXPECT_EQ(Listing(dir / "theirs"), "experiment.yaml\n");
}

TEST(StagingDir, AFolderSomeoneFilledWhileTheWorkRanIsNotReplaced) {
  const fs::path dir = FreshTempDir("staging_taken_meanwhile");
  const fs::path target = dir / "outputs";
  {
    StagingDir staging(target, "out", "run", {});
    std::ofstream(staging.path() / "log.csv") << "rows";
    fs::create_directories(target);
    std::ofstream(target / "notes.txt") << "put here while pneumarm ran";
    EXPECT_THROW(staging.Commit(), InputError);
  }
  EXPECT_EQ(Listing(dir), "outputs\n");
  EXPECT_EQ(Listing(target), "notes.txt\n");
}

TEST(StagingDir, AnUnwritableParentIsAClearInputError) {
  const fs::path dir = FreshTempDir("staging_unwritable");
  std::ofstream(dir / "a_file") << "x";
  try {
    StagingDir staging(dir / "a_file" / "outputs", "out", "run", {});
    FAIL() << "a folder below a file must fail";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create the output folder"), std::string::npos)
        << e.what();
  }
}

// a folder filled in place (a Slurm job's): made with the marker, kept when it holds
// one, given one when empty; a user's folder or file is refused untouched
TEST(OutputFolderInPlace, ItHoldsTheMarkerAndIsNeverAUsersFolder) {
  const fs::path dir = FreshTempDir("in_place");
  MakeOutputFolderInPlace(dir / "job", "--out", "sweep --slurm", {});
  EXPECT_EQ(Listing(dir), "job\n");  // no temporary left
  EXPECT_EQ(Listing(dir / "job"), std::string(kOutputMarkerName) + "\n");
  EXPECT_EQ(ReadText(dir / "job" / kOutputMarkerName), OutputMarkerText("sweep --slurm"));
  // an earlier job folder: its files stay
  std::ofstream(dir / "job" / "sweep.sbatch") << "#!/bin/sh\n";
  MakeOutputFolderInPlace(dir / "job", "--out", "sweep --slurm", {});
  EXPECT_EQ(Listing(dir / "job"), std::string(kOutputMarkerName) + "\nsweep.sbatch\n");
  // an empty folder becomes one
  fs::create_directories(dir / "empty");
  MakeOutputFolderInPlace(dir / "empty", "--job-dir", "sweep", {});
  EXPECT_EQ(Listing(dir / "empty"), std::string(kOutputMarkerName) + "\n");
  // a user's folder and file: refused, untouched
  fs::create_directories(dir / "mine");
  std::ofstream(dir / "mine" / "notes.txt") << "mine";
  std::ofstream(dir / "file") << "mine";
  EXPECT_THROW(MakeOutputFolderInPlace(dir / "mine", "--out", "sweep --slurm", {}), InputError);
  EXPECT_THROW(MakeOutputFolderInPlace(dir / "file", "--out", "sweep --slurm", {}), InputError);
  EXPECT_EQ(Listing(dir / "mine"), "notes.txt\n");
  EXPECT_EQ(ReadText(dir / "file"), "mine");
  EXPECT_EQ(Listing(dir), "empty\nfile\njob\nmine\n");
}

}  // namespace
}  // namespace pneumarm::config
