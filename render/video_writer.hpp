// H.264 MP4 through libavcodec/libavformat, encoded on its own thread so the
// render loop never waits for the encoder (frames queue up to a small bound).
// The file is written under a temporary name and renamed by finish(); a
// writer destroyed before finish() leaves nothing behind.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace wire::render {

struct VideoOptions {
  int width = 1280, height = 720;  // even numbers (4:2:0 chroma)
  int fps = 30;
  int threads = 1;                 // encoder threads
  int crf = 23;                    // x264 quality: 0 (lossless) to 51
  std::string preset = "veryfast";
};

class VideoWriter {
 public:
  // Throws RenderError (bad size, no H.264 encoder) or engine::OutputError (cannot write).
  VideoWriter(const std::string& path, const VideoOptions& opt);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Queues a frame, RGBA top row first; copies it, so the caller may reuse
  // its buffer at once. Blocks only when the encoder is a few frames behind.
  void add_frame(const uint8_t* rgba);
  // Encodes what is queued, writes the trailer, renames into place.
  void finish();
  int frames() const;
  std::string encoder() const;  // "libx264", or the H.264 encoder found

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wire::render
