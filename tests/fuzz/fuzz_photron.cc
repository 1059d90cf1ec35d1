// A Photron recording (tracker/src/photron.cc through open_footage): the input up to its first NUL
// byte is the .cih header, the rest the .mraw frame data; every frame announced is read.
#include <cstring>

#include "flexid/tracker/footage.h"
#include "fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const uint8_t* nul = static_cast<const uint8_t*>(std::memchr(data, 0, size));
  const size_t cih = nul ? static_cast<size_t>(nul - data) : size;
  const std::string path = flexid::fuzz::write_file("rec.cih", data, cih);
  flexid::fuzz::write_file("rec.mraw", data + std::min(size, cih + 1), size - std::min(size, cih + 1));
  try {
    auto reader = flexid::tracker::open_footage(path, {});
    cv::Mat frame;
    while (reader->read(frame)) {
    }
  } catch (const flexid::tracker::FootageError&) {
  } catch (const std::invalid_argument&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "the Photron reader let through %s\n", e.what());
    std::abort();
  }
  return 0;
}
