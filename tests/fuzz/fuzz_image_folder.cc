// An image folder's listing (tracker/src/footage.cc): the first line of the input is the folder's
// `fps` file (absent when the line is "-"), each further line the name of an (empty) file in it.
#include <sstream>

#include "flexid/tracker/footage.h"
#include "fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fs = std::filesystem;
  const fs::path dir = flexid::fuzz::scratch() / "folder";
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::string line;
  std::getline(in, line);
  if (line != "-") std::ofstream(dir / "fps") << line;
  for (int n = 0; n < 64 && std::getline(in, line);) {
    // A name, not a path: no '/', no NUL, not "." or "..", not too long for the file system.
    if (line.empty() || line.size() > 200 || line.find('/') != std::string::npos || line.find('\0') != std::string::npos ||
        line == "." || line == ".." || line == "fps")
      continue;
    std::ofstream(dir / line).put('x');
    ++n;
  }
  try {
    auto reader = flexid::tracker::open_footage(dir.string(), {});
    cv::Mat frame;
    while (reader->read(frame)) {
    }
  } catch (const flexid::tracker::FootageError&) {
  } catch (const std::invalid_argument&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "the image folder reader let through %s\n", e.what());
    std::abort();
  }
  return 0;
}
