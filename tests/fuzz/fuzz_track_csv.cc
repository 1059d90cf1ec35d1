// TRACK.csv (apps/track_csv.cc): parsed, then every signal column's valid samples taken.
#include "fuzz_file.h"
#include "track_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = flexid::fuzz::write_file("track.csv", data, size);
  flexid::fuzz::expect_refusal_or_success([&] {
    const flexid::app::TrackTable t = flexid::app::read_track_csv(path);
    for (const char* signal : {"y_m", "x_m", "v_px", "u_px", "z_m"}) {
      try {
        (void)flexid::app::valid_samples(t, signal);
      } catch (const flexid::app::InputError&) {
      }
    }
  });
  return 0;
}
