// pneumarm render: a short video and a still from the built program, and each kind of
// bad input ending with exit code 2, one message and no file left behind.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "../support/child_process.hpp"
#include "../support/files.hpp"
#include "../support/run_command.hpp"

namespace {

namespace fs = std::filesystem;

using Result = pneumarm::testing::CommandResult;

// `command` with its stderr folded into `out`
Result Shell(const std::string& command) {
  return pneumarm::testing::RunCommand(command + " 2>&1");
}

const std::string kRender = std::string(PNEUMARM_BINARY_DIR "/bin/pneumarm render ") +
                            PNEUMARM_SOURCE_DIR "/config/experiments/variable_ppva.yaml ";

class RenderCli : public ::testing::Test {
 protected:
  RenderCli()
      : dir_(fs::temp_directory_path() / ("pneumarm_render_cli_" + std::to_string(::getpid()))) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~RenderCli() override { fs::remove_all(dir_); }
  bool Empty() const { return fs::is_empty(dir_); }
  fs::path dir_;
};

TEST_F(RenderCli, ShortVideoAndStill) {
  const fs::path video = dir_ / "clip.mp4";
  const Result r = Shell(kRender + "--out " + video.string() +
                         " --size 128x96 --fps 15 --from 10 --to 12 --camera top --no-shadows");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const Result probe =
      Shell("ffprobe -v error -show_streams -show_format -of json " + video.string());
  ASSERT_EQ(probe.exit_code, 0) << probe.out;
  const auto info = nlohmann::json::parse(probe.out);
  EXPECT_EQ(info["streams"][0]["codec_name"], "h264");
  EXPECT_EQ(info["streams"][0]["width"], 128);
  EXPECT_EQ(info["streams"][0]["nb_frames"], "30");
  EXPECT_NEAR(std::stod(info["format"]["duration"].get<std::string>()), 2.0, 1e-3);

  const fs::path still = dir_ / "still.png";
  const Result s = Shell(kRender + "--out " + still.string() + " --size 101x77 --frame 30");
  ASSERT_EQ(s.exit_code, 0) << s.out;
  const Result size = Shell("ffprobe -v error -show_streams -of json " + still.string());
  const auto png = nlohmann::json::parse(size.out);
  EXPECT_EQ(png["streams"][0]["codec_name"], "png");
  EXPECT_EQ(png["streams"][0]["width"], 101);
  EXPECT_EQ(png["streams"][0]["height"], 77);
}

TEST_F(RenderCli, BadInputIsExitCode2WithNoFileLeft) {
  const std::string out = " --out " + (dir_ / "v.mp4").string();
  const struct {
    std::string args;
    std::string message;
  } cases[] = {
      {out + " --camera side", "overview, top, transmission"},
      {out + " --size 641x480", "even width and height"},
      {out + " --size 0x480", "between 1 and"},
      {out + " --size large", "WIDTHxHEIGHT"},
      {out + " --from 50 --to 70", "outside the run"},
      {out + " --from 5 --to 4", "--to 4 s: must come after the first frame's time, 5 s"},
      {out + " --fps 0", "--fps"},
      {" --out " + (dir_ / "s.png").string() + " --frame -1", "outside the run"},
      // NaN printed the path and wrote nothing, with exit code 0
      {" --out " + (dir_ / "s.png").string() + " --frame nan", "--frame nan s: outside the run"},
      {" --out " + (dir_ / "s.mp4").string() + " --frame 3", "written as .png"},
      {" --out " + (dir_ / "missing" / "v.mp4").string(), "not writable"},
      {out + " --replay " + (dir_ / "no-run").string(), "log.csv"},
  };
  for (const auto& c : cases) {
    const Result r = Shell(kRender + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_TRUE(Empty()) << c.args;
  }
}

TEST_F(RenderCli, OutReplacesOnlyAVideoOrAStillAndNoFolderOrOtherFile) {
  // a user's file named like a video, a folder, a FIFO: refused before the run
  std::ofstream(dir_ / "notes.mp4") << "not a video";
  fs::create_directories(dir_ / "folder.mp4");
  ASSERT_EQ(::mkfifo((dir_ / "pipe.mp4").c_str(), 0644), 0);
  const struct {
    std::string out;
    std::string message;
  } cases[] = {{(dir_ / "notes.mp4").string(), "is a file that is not an MP4 video"},
               {(dir_ / "folder.mp4").string(), "is a folder"},
               {(dir_ / "pipe.mp4").string(), "special file"}};
  for (const auto& c : cases) {
    const Result r = Shell(kRender + "--out " + c.out + " --size 64x48");
    EXPECT_EQ(r.exit_code, 2) << c.out << "\n" << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.out << "\n" << r.out;
  }
  EXPECT_EQ(pneumarm::testing::ReadText(dir_ / "notes.mp4"), "not a video");
  // a still of an earlier render is replaced by the next
  const fs::path still = dir_ / "still.png";
  ASSERT_EQ(Shell(kRender + "--out " + still.string() + " --size 32x24 --frame 1").exit_code, 0);
  const Result again = Shell(kRender + "--out " + still.string() + " --size 40x30 --frame 2");
  EXPECT_EQ(again.exit_code, 0) << again.out;
  std::ofstream(dir_ / "photo.png") << "a user's picture, not PNG";
  const Result refused =
      Shell(kRender + "--out " + (dir_ / "photo.png").string() + " --size 32x24 --frame 1");
  EXPECT_EQ(refused.exit_code, 2) << refused.out;
  EXPECT_NE(refused.out.find("not a PNG image"), std::string::npos) << refused.out;
}

TEST_F(RenderCli, SigintAndSigtermRemoveTheTemporaryVideoAndExit130And143) {
  for (int signal_number : {SIGINT, SIGTERM}) {
    const fs::path dir = pneumarm::testing::FreshTempDir("render_cli_signal_" +
                                                         std::to_string(signal_number));
    const fs::path video = dir / "clip.mp4";
    pneumarm::testing::ExpectASignalLeavesNothing(
        {"render", PNEUMARM_SOURCE_DIR "/config/experiments/variable_ppva.yaml", "--out",
         video.string(), "--size", "64x48", "--fps", "10", "--no-shadows"},
        dir,
        [&] { return !pneumarm::testing::EntriesContaining(dir, "clip.mp4.tmp-").empty(); },
        signal_number);
    EXPECT_FALSE(fs::exists(video));
  }
}

}  // namespace
