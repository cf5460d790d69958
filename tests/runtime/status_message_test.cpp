// Status texts are true wherever the status is returned (issue 23, item 5): out of memory is
// also the controller's, the automaton's and the scan setup's, not only hjt_open's.
#include <catch2/catch.hpp>
#include <cstring>
#include <string>

#include "hjtab/hjt_automaton.h"
#include "hjtab/hjtab.h"

namespace {

std::string message(hjt_status s) { return hjt_status_message(s); }

}  // namespace

TEST_CASE("every status has its own text, naming every place that returns it",
          "[runtime][status]") {
  CHECK(message(HJT_OK) == "ok");
  CHECK(message(HJT_OUTSIDE) ==
        "point outside the grid's box: clamped to the box, outside_slope times the distance added"
        " (a warning: the result was written)");
  CHECK(message(HJT_ERR_ARGUMENT) ==
        "invalid argument (null pointer, index, count or option out of range, non-finite number,"
        " a cache of another table, or a point so far off the grid that its value overflows)");
  CHECK(message(HJT_ERR_IO) == "cannot open, size or map the file, or it is not a regular file");
  CHECK(message(HJT_ERR_NO_MEMORY) ==
        "out of memory: what this call needs could not be allocated (opening a table, or creating"
        " a cache, a controller, an automaton or a decoder), or the table would need more than the"
        " open's memory budget (hjt_open_options.max_memory)");
  CHECK(message(HJT_ERR_LAYOUT) ==
        "inconsistent or absurd size, offset, count or shape in the file or payload, or a payload"
        " that decodes to a non-finite value");
  CHECK(message(HJT_ERR_CODEC) ==
        "a section or payload uses a codec this runtime cannot decode, or one its section type"
        " does not allow (ZFP: build the runtime with HJTAB_RUNTIME_ZFP=ON)");
  CHECK(message(HJT_ERR_MISSING) ==
        "a required section is missing (GRID, SITUATIONS, METADATA, a situation's VALUES, or the"
        " CLOUD section a controller asks for)");
  CHECK(message(static_cast<hjt_status>(-14)) == "unknown status");  // in range, not a status
  const hjt_status all[] = {HJT_OK,
                            HJT_OUTSIDE,
                            HJT_ERR_ARGUMENT,
                            HJT_ERR_IO,
                            HJT_ERR_NO_MEMORY,
                            HJT_ERR_TRUNCATED,
                            HJT_ERR_MAGIC,
                            HJT_ERR_VERSION,
                            HJT_ERR_ENDIAN,
                            HJT_ERR_HEADER_HASH,
                            HJT_ERR_CHECKSUM,
                            HJT_ERR_LAYOUT,
                            HJT_ERR_CODEC,
                            HJT_ERR_MISSING,
                            HJT_ERR_ALIGNMENT};
  for (const hjt_status a : all)
    for (const hjt_status b : all)
      if (a != b) CHECK(message(a) != message(b));
  for (const hjt_status a : all) CHECK(message(a) != "unknown status");
}

TEST_CASE("the automaton's out-of-memory refusal does not claim a table was being opened",
          "[runtime][status]") {
#if defined(__SANITIZE_ADDRESS__)
  WARN("skipped under AddressSanitizer: it aborts on a 1 TiB calloc instead of returning NULL");
#else
  hjt_automaton_options o;
  hjt_automaton_default_options(&o);
  o.max_obstacles = 1u << 16;  // the limits allowed: 2^16 obstacles of 2^20 points, 1 TiB
  o.max_points = 1u << 20;
  hjt_status st = HJT_OK;
  hjt_automaton* a = hjt_automaton_create(&o, nullptr, &st);
  if (a) {  // a machine that lends 1 TiB: nothing to check here
    hjt_automaton_destroy(a);
    WARN("skipped: calloc of 1 TiB succeeded");
    return;
  }
  CHECK(st == HJT_ERR_NO_MEMORY);
  const std::string m = message(st);
  CHECK(m.find("automaton") != std::string::npos);
  CHECK(m.find("while opening the table") == std::string::npos);
#endif
}
