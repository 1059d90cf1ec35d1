// Linked into a program (the test suites), installs the OpenCV codecs before main() so that the
// footage readers and writers use them directly instead of loading libflexid_footage.so.
#include "footage_opencv.h"

namespace {

const bool installed = [] {
  flexid::tracker::use_footage_codecs(&flexid::tracker::opencv_footage_codecs());
  return true;
}();

}  // namespace
