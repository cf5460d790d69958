// The message table behind hjt_status_message: one fixed sentence per status code.
#include "hjtab/hjtab.h"

extern "C" const char* hjt_status_message(hjt_status status) {
  switch (status) {
    case HJT_OK: return "ok";
    case HJT_OUTSIDE:
      return "point outside the grid's box: clamped to the box, outside_slope times the distance"
             " added (a warning: the result was written)";
    case HJT_ERR_ARGUMENT:
      return "invalid argument (null pointer, index, count or option out of range, non-finite"
             " number, a cache of another table, or a point so far off the grid that its value"
             " overflows)";
    case HJT_ERR_IO:
      return "cannot open, size or map the file, or it is not a regular file";
    case HJT_ERR_NO_MEMORY:
      return "out of memory: what this call needs could not be allocated (opening a table, or"
             " creating a cache, a controller, an automaton or a decoder), or the table would"
             " need more than the open's memory budget (hjt_open_options.max_memory)";
    case HJT_ERR_TRUNCATED: return "file is truncated (shorter than its header says)";
    case HJT_ERR_MAGIC: return "not a .hjt file (wrong magic bytes)";
    case HJT_ERR_VERSION: return "unsupported .hjt format major version";
    case HJT_ERR_ENDIAN: return "file has the wrong byte order (big-endian)";
    case HJT_ERR_HEADER_HASH: return "header or section table is corrupted (hash mismatch)";
    case HJT_ERR_CHECKSUM: return "a section payload is corrupted (checksum mismatch)";
    case HJT_ERR_LAYOUT:
      return "inconsistent or absurd size, offset, count or shape in the file or payload, or a"
             " payload that decodes to a non-finite value";
    case HJT_ERR_CODEC:
      return "a section or payload uses a codec this runtime cannot decode, or one its section"
             " type does not allow (ZFP: build the runtime with HJTAB_RUNTIME_ZFP=ON)";
    case HJT_ERR_MISSING:
      return "a required section is missing (GRID, SITUATIONS, METADATA, a situation's VALUES,"
             " or the CLOUD section a controller asks for)";
    case HJT_ERR_ALIGNMENT: return "buffer is not 8-byte aligned";
  }
  return "unknown status";
}
