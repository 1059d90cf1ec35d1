#include "footage_opencv.h"

#include <utility>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

namespace flexid::tracker {

namespace {

class OpenCvVideoInput : public VideoInput {
 public:
  explicit OpenCvVideoInput(std::unique_ptr<cv::VideoCapture> cap) : cap_(std::move(cap)) {}
  VideoProperties properties() const override {
    VideoProperties p;
    p.width = static_cast<int>(cap_->get(cv::CAP_PROP_FRAME_WIDTH));
    p.height = static_cast<int>(cap_->get(cv::CAP_PROP_FRAME_HEIGHT));
    p.frame_count = cap_->get(cv::CAP_PROP_FRAME_COUNT);
    p.fps = cap_->get(cv::CAP_PROP_FPS);
    return p;
  }
  bool read(cv::Mat& frame) override { return cap_->read(frame); }
  double position_ms() const override { return cap_->get(cv::CAP_PROP_POS_MSEC); }

 private:
  std::unique_ptr<cv::VideoCapture> cap_;
};

class OpenCvVideoOutput : public VideoOutput {
 public:
  explicit OpenCvVideoOutput(std::unique_ptr<cv::VideoWriter> writer) : writer_(std::move(writer)) {}
  void write(const cv::Mat& frame) override { writer_->write(frame); }
  void release() override { writer_->release(); }

 private:
  std::unique_ptr<cv::VideoWriter> writer_;
};

int fourcc_of(VideoCodec codec) {
  switch (codec) {
    case VideoCodec::motion_jpeg:
      return cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
    case VideoCodec::ffv1:
      return cv::VideoWriter::fourcc('F', 'F', 'V', '1');
    case VideoCodec::h264:
      return cv::VideoWriter::fourcc('a', 'v', 'c', '1');
  }
  return 0;
}

class OpenCvCodecs : public FootageCodecs {
 public:
  std::unique_ptr<VideoInput> open_video(const std::string& path) const override {
    auto cap = std::make_unique<cv::VideoCapture>();
    cap->open(path, cv::CAP_FFMPEG);
    if (!cap->isOpened()) return nullptr;
    return std::make_unique<OpenCvVideoInput>(std::move(cap));
  }
  std::unique_ptr<VideoOutput> create_video(const std::string& path, VideoCodec codec, double fps,
                                            cv::Size size) const override {
    auto writer = std::make_unique<cv::VideoWriter>();
    const std::vector<int> params = {cv::VIDEOWRITER_PROP_IS_COLOR, 0};
    if (!writer->open(path, cv::CAP_FFMPEG, fourcc_of(codec), fps, size, params) || !writer->isOpened()) return nullptr;
    return std::make_unique<OpenCvVideoOutput>(std::move(writer));
  }
  cv::Mat read_image(const std::string& path) const override {
    try {
      return cv::imread(path, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception&) {
      return cv::Mat();
    }
  }
  bool write_image(const std::string& path, const cv::Mat& image, int png_compression) const override {
    if (png_compression < 0) return cv::imwrite(path, image);
    return cv::imwrite(path, image, {cv::IMWRITE_PNG_COMPRESSION, png_compression});
  }
  std::vector<unsigned char> encode_image(const std::string& ext, const cv::Mat& image) const override {
    std::vector<unsigned char> bytes;
    if (!cv::imencode(ext, image, bytes)) bytes.clear();
    return bytes;
  }
};

}  // namespace

const FootageCodecs& opencv_footage_codecs() {
  static const OpenCvCodecs codecs;
  return codecs;
}

}  // namespace flexid::tracker
