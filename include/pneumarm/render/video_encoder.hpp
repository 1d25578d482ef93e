#pragma once
// H.264 video in an MP4 file through libavcodec/libavformat (libx264, yuv420p). The
// encoding runs on its own thread fed through a bounded queue of frames, so that it
// overlaps the rendering; the file appears under its name only once complete.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "pneumarm/render/offscreen_renderer.hpp"

namespace pneumarm::render {

// encoder settings; the defaults look clean on the arm's flat shading and keep the
// encoder well under the renderer's cost (docs/render.md has the measurements)
struct VideoSettings {
  int width_px = 640;           // even (yuv420p halves the chroma)
  int height_px = 480;           // even
  int fps = 30;                  // frames per second, 1..kMaxFps
  int crf = 20;                  // x264 constant rate factor: 0 lossless .. 51 worst
  std::string preset = "veryfast";  // x264 speed/size trade-off
  int queue_frames = 8;          // frames rendered ahead of the encoder, >= 1
};

// throws InputError unless the sizes are even and within the image limits, the frame
// rate within 1..kMaxFps and the CRF within 0..51
void CheckVideoSettings(const VideoSettings& settings);

// one MP4 being written; frames go in from one thread, the encoder runs on its own
class VideoEncoder {
 public:
  // checks the settings, opens `<target>.tmp-<pid>` and starts the encoding thread;
  // throws InputError (bad settings, folder not writable) before writing anything
  VideoEncoder(std::filesystem::path target, const VideoSettings& settings);
  // without Finish(): stops the thread and removes the temporary file
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // queues a copy of `frame` (its size must match the settings), waiting while the
  // queue is full; rethrows an error of the encoding thread
  void Push(const Image& frame);
  // encodes what is queued, writes the trailer and renames the file to the target
  void Finish();

  // frames handed to Push so far
  int frames_pushed() const { return frames_pushed_; }

 private:
  struct Codec;  // the libav state: used by the encoding thread, then by Finish()

  void EncodeLoop();
  void StopThread();

  std::filesystem::path target_;
  std::filesystem::path temp_;
  VideoSettings settings_;
  std::unique_ptr<Codec> codec_;
  int frames_pushed_ = 0;
  bool finished_ = false;

  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::vector<std::uint8_t>> queue_;  // frames waiting for the encoder
  std::vector<std::vector<std::uint8_t>> spare_;  // buffers to reuse
  bool closing_ = false;  // no more frames will come
  bool aborted_ = false;  // drop what is queued and stop
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace pneumarm::render
