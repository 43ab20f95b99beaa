#pragma once

// The demo video (DIR/demo.mp4), written so that an interrupted run leaves no file that looks
// complete: frames go to "<stem>.partial<ext>" and close() renames it to the final name. A writer
// destroyed without close() (an exception, a cancelled run) removes its partial file.
//
// Codec: H.264 ("avc1") in an .mp4 container through OpenCV's FFmpeg back-end, which browsers and
// slide software play. When that cannot be opened (an FFmpeg without an H.264 encoder), MPEG-4
// Part 2 ("mp4v") in the same .mp4; when neither can (an OpenCV without FFmpeg), Motion-JPEG in an
// .avi next to it. A fallback comes with a warning (logged, and in fallbackMessage()) that says
// which codec was written and why; codec() says which in every case.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace cv {
class VideoWriter;
}

namespace sarpd::sim {

enum class VideoCodec {
  kH264,        ///< "avc1" in .mp4: the first choice
  kMpeg4Part2,  ///< "mp4v" in .mp4: when FFmpeg has no H.264 encoder
  kMotionJpeg,  ///< "MJPG" in .avi: when OpenCV has no FFmpeg
};

/// ffprobe's name of the codec ("h264", "mpeg4", "mjpeg"), as the report and metrics.json give it.
[[nodiscard]] const char* toString(VideoCodec codec);

class VideoWriter {
 public:
  VideoWriter();
  ~VideoWriter();
  VideoWriter(VideoWriter&&) noexcept;
  VideoWriter& operator=(VideoWriter&&) noexcept;
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Starts a video of `size` (BGR frames) at `fps` frames per second. Throws sarpd::Error naming
  /// the path when its folder does not exist or neither codec can open the file there, and when
  /// fps is not finite and > 0, the size is not positive, or this writer is already open.
  void open(const std::filesystem::path& path, double fps, cv::Size size);

  /// Appends one frame: CV_8UC3 of exactly the size given to open(), else sarpd::Error (nothing
  /// written). Throws sarpd::Error when the writer is not open.
  void write(const cv::Mat& frame);

  /// Finishes the file and renames it to its final name, which it returns (path() of open, or the
  /// .avi of the fallback). Throws sarpd::Error when not open or the rename fails.
  std::filesystem::path close();

  [[nodiscard]] bool isOpen() const;
  /// The name the finished video gets (set by open()).
  [[nodiscard]] const std::filesystem::path& path() const { return final_path_; }
  /// The codec open() chose (H.264 unless a fallback message says otherwise).
  [[nodiscard]] VideoCodec codec() const { return codec_; }
  /// Empty, or why a fallback codec is in use.
  [[nodiscard]] const std::string& fallbackMessage() const { return fallback_message_; }
  [[nodiscard]] std::size_t framesWritten() const { return frames_written_; }

 private:
  void discard() noexcept;

  std::unique_ptr<cv::VideoWriter> writer_;
  std::filesystem::path final_path_;
  std::filesystem::path partial_path_;
  std::string fallback_message_;
  cv::Size size_;
  VideoCodec codec_ = VideoCodec::kH264;
  std::size_t frames_written_ = 0;
};

}  // namespace sarpd::sim
