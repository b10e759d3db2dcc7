// The run's animation as a WebM (VP8) video: frames are piped as raw RGB to
// Debian's ffmpeg, which encodes them. VP8/WebM because every browser plays
// it (Chromium dropped Ogg Theora), and single-threaded bit-exact encoding so
// the same frames give the same bytes.
#pragma once
#include <stdexcept>
#include <string>
#include <sys/types.h>

#include "viz/offscreen.hpp"

namespace ava::viz {

/// ffmpeg is not installed, or it failed; what() is one line for the report.
class VideoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// True when an `ffmpeg` executable is on PATH.
bool ffmpeg_available();

class WebmWriter {
 public:
  /// Starts ffmpeg writing `path` (width and height even, fps > 0). Throws
  /// VideoError when ffmpeg is missing ("install the package ffmpeg").
  WebmWriter(const std::string& path, int width, int height, double fps);
  ~WebmWriter();  ///< kills an unfinished encoder and removes its output
  WebmWriter(const WebmWriter&) = delete;
  WebmWriter& operator=(const WebmWriter&) = delete;

  /// One frame, `width` x `height`. Throws VideoError if the encoder died.
  void add(const Image& frame);
  /// Closes the pipe and waits; throws VideoError unless ffmpeg succeeded.
  void finish();
  int frames() const { return frames_; }

 private:
  std::string path_;
  int width_, height_;
  pid_t pid_ = -1;
  int fd_ = -1;  ///< the encoder's stdin
  std::string log_path_;
  int frames_ = 0;
  bool finished_ = false;
};

}  // namespace ava::viz
