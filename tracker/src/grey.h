// Private: a region of a frame as float grey levels. Frames are grey (CV_8U, CV_16U, CV_32F) or
// colour (3 or 4 channels, BGR order as OpenCV decodes video); colour is converted only here, on the
// pixels the tracker looks at.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace flexid::tracker {

inline void grey_float(const cv::Mat& src, cv::Mat1f& out) {
  if (src.channels() == 1) {
    src.convertTo(out, CV_32F);
    return;
  }
  cv::Mat f;
  src.convertTo(f, CV_MAKETYPE(CV_32F, src.channels()));
  cv::cvtColor(f, out, src.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
}

}  // namespace flexid::tracker
