// libflexid_footage.so's one entry point, found by the loader (footage_io.cc) with dlsym.
#include "footage_opencv.h"

extern "C" __attribute__((visibility("default"))) const flexid::tracker::FootageCodecs* flexid_footage_codecs_v1() {
  return &flexid::tracker::opencv_footage_codecs();
}
