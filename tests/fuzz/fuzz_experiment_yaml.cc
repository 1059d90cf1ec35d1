// experiment.yaml (apps/experiment_yaml.cc, beam_yaml.cc, plate_yaml.cc, fit_yaml.cc: the beam, the
// plate and the fit: section), through the reader every verb uses.
#include "experiment_yaml.h"
#include "fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = flexid::fuzz::write_file("experiment.yaml", data, size);
  flexid::fuzz::expect_refusal_or_success([&] { (void)flexid::app::read_experiment_file(path); });
  return 0;
}
