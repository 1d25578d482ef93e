// pneumarm render: a short video and a still from the built program, and each kind of
// bad input ending with exit code 2, one message and no file left behind.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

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
      {out + " --from 5 --to 4", "from < to"},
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

}  // namespace
