// libFuzzer target: arbitrary bytes through the runtime's .hjt reader (hjt_open_buffer), then a
// value query per situation; the reader must refuse or serve, never read out of bounds.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "hjtab/hjtab.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<double> aligned(size / 8 + 8);  // the buffer API needs 8-byte alignment
  if (size) std::memcpy(aligned.data(), data, size);
  hjt_status status = HJT_OK;
  char detail[256];
  hjt_table* t = hjt_open_buffer_ex(aligned.data(), size, &status, detail, sizeof detail);
  if (!t) return 0;
  double x[8] = {0.1, -0.2, 0.3, 1e9, -1e9, 0.5, 0.0, 2.0};
  for (std::uint32_t s = 0; s < hjt_situation_count(t); ++s) {
    double v = 0;
    hjt_value(t, s, x, &v);
  }
  std::size_t len = 0;
  (void)hjt_metadata(t, &len);
  hjt_close(t);
  return 0;
}
