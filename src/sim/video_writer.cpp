#include <cmath>
#include <system_error>
#include <utility>

#include <fmt/format.h>
#include <opencv2/videoio.hpp>
#include <spdlog/spdlog.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/video_writer.hpp>

namespace sarpd::sim {
namespace {

namespace fs = std::filesystem;

// "<stem>.partial<ext>": the extension stays last because FFmpeg picks the container from it.
fs::path partialName(const fs::path& file) {
  fs::path p = file;
  p.replace_filename(file.stem().string() + ".partial" + file.extension().string());
  return p;
}

std::unique_ptr<cv::VideoWriter> tryOpen(const fs::path& file, const char (&fourcc)[5], double fps,
                                         cv::Size size) {
  auto w = std::make_unique<cv::VideoWriter>();
  // Any backend that takes the file: FFmpeg for avc1 or mp4v in MP4; OpenCV's own MJPG/AVI writer
  // otherwise.
  if (!w->open(file.string(), cv::VideoWriter::fourcc(fourcc[0], fourcc[1], fourcc[2], fourcc[3]),
               fps, size, true))
    return nullptr;
  return w;
}

}  // namespace

const char* toString(VideoCodec codec) {
  switch (codec) {
    case VideoCodec::kH264:
      return "h264";
    case VideoCodec::kMpeg4Part2:
      return "mpeg4";
    case VideoCodec::kMotionJpeg:
      return "mjpeg";
  }
  return "unknown";
}

VideoWriter::VideoWriter() = default;
VideoWriter::~VideoWriter() {
  discard();
}
VideoWriter::VideoWriter(VideoWriter&&) noexcept = default;
VideoWriter& VideoWriter::operator=(VideoWriter&& other) noexcept {
  if (this != &other) {
    discard();
    writer_ = std::move(other.writer_);
    final_path_ = std::move(other.final_path_);
    partial_path_ = std::move(other.partial_path_);
    fallback_message_ = std::move(other.fallback_message_);
    size_ = other.size_;
    codec_ = other.codec_;
    frames_written_ = other.frames_written_;
  }
  return *this;
}

bool VideoWriter::isOpen() const {
  return writer_ != nullptr;
}

void VideoWriter::open(const fs::path& path, double fps, cv::Size size) {
  const std::string name = path.string();
  if (isOpen()) throw Error::inFile(name, "", "video writer is already open");
  if (!std::isfinite(fps) || fps <= 0.0)
    throw Error::inFile(name, "fps", fmt::format("must be finite and > 0, got {}", fps));
  if (size.width <= 0 || size.height <= 0)
    throw Error::inFile(name, "size",
                        fmt::format("must be positive, got {}x{}", size.width, size.height));
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw Error::inFile(
        name, "", fmt::format("cannot write video: folder {} does not exist", folder.string()));

  fallback_message_.clear();
  fs::path target = path;
  fs::path partial = partialName(target);
  VideoCodec codec = VideoCodec::kH264;
  auto writer = tryOpen(partial, "avc1", fps, size);
  if (!writer) {
    fs::remove(partial, ec);  // a backend may have created it before giving up
    codec = VideoCodec::kMpeg4Part2;
    writer = tryOpen(partial, "mp4v", fps, size);
    if (writer)
      fallback_message_ = fmt::format(
          "{}: cannot write H.264 (avc1) video, has this FFmpeg no H.264 encoder? Writing "
          "MPEG-4 Part 2 (mp4v) instead, which browsers may not play",
          name);
  }
  if (!writer) {
    codec = VideoCodec::kMotionJpeg;
    target.replace_extension(".avi");
    const fs::path mjpg_partial = partialName(target);
    writer = tryOpen(mjpg_partial, "MJPG", fps, size);
    if (!writer) {
      fs::remove(partial, ec);
      fs::remove(mjpg_partial, ec);
      throw Error::inFile(name, "",
                          "cannot open video for writing (tried H.264 and mp4v in MP4, and MJPG "
                          "in AVI): is the folder writable?");
    }
    fs::remove(partial, ec);
    partial = mjpg_partial;
    fallback_message_ = fmt::format(
        "{}: cannot write H.264 or MPEG-4 (mp4v) video, is OpenCV built without FFmpeg? "
        "Writing Motion-JPEG to {} instead",
        name, target.string());
  }
  if (!fallback_message_.empty()) spdlog::warn("{}", fallback_message_);
  writer_ = std::move(writer);
  final_path_ = target;
  partial_path_ = partial;
  size_ = size;
  codec_ = codec;
  frames_written_ = 0;
}

void VideoWriter::write(const cv::Mat& frame) {
  if (!isOpen()) throw Error("VideoWriter::write: the writer is not open");
  if (frame.type() != CV_8UC3 || frame.size() != size_)
    throw Error::inFile(final_path_.string(), "frame",
                        fmt::format("frame {} must be a {}x{} BGR image (CV_8UC3), got {}x{} with "
                                    "{} channel(s) of depth {}",
                                    frames_written_, size_.width, size_.height, frame.cols,
                                    frame.rows, frame.channels(), frame.depth()));
  writer_->write(frame);
  ++frames_written_;
}

fs::path VideoWriter::close() {
  if (!isOpen()) throw Error("VideoWriter::close: the writer is not open");
  writer_->release();  // writes the container's trailer (the MP4 index)
  writer_.reset();
  std::error_code ec;
  fs::rename(partial_path_, final_path_, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(partial_path_, ec);
    throw Error::inFile(final_path_.string(), "",
                        fmt::format("cannot rename the finished video into place: {}", why));
  }
  return final_path_;
}

void VideoWriter::discard() noexcept {
  if (!writer_) return;
  try {
    writer_->release();
  } catch (...) {  // a destructor must not throw; the file is removed anyway
  }
  writer_.reset();
  std::error_code ec;
  fs::remove(partial_path_, ec);
}

}  // namespace sarpd::sim
