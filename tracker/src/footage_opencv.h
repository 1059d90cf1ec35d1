// The footage codecs implemented with OpenCV's videoio and imgcodecs: what libflexid_footage.so
// exports, and what programs linking flexid_footage_opencv directly may install.
#pragma once

#include "flexid/tracker/footage_io.h"

namespace flexid::tracker {

const FootageCodecs& opencv_footage_codecs();

}  // namespace flexid::tracker
