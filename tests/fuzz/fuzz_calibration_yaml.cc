// calibration.yaml (apps/calibration_yaml.cc): planar, planar with a lens model, perspective cameras.
#include "calibration_yaml.h"
#include "fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = flexid::fuzz::write_file("calibration.yaml", data, size);
  flexid::fuzz::expect_refusal_or_success([&] { (void)flexid::app::read_calibration(path); });
  return 0;
}
