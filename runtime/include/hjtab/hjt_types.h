/* What every header of the runtime's C API shares: the status codes, the opaque table and the
 * fixed array sizes of the API's structs. hjtab.h and hjt_controller.h both include it, so neither
 * includes the other's declarations to get them, and neither brings in the on-disk layout
 * (hjt_layout.h: include it to read or write .hjt bytes yourself). */
#ifndef HJTAB_HJT_TYPES_H
#define HJTAB_HJT_TYPES_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Array sizes of the API's structs; the on-disk layout (hjt_layout.h) uses the same limits. */
#define HJT_MAX_DIMS 8
#define HJT_CLOUD_MAX_CONTROLS 4
#define HJT_CLOUD_MAX_SEGMENTS 8

/* Every call reports through hjt_status; hjt_status_message() gives the text.
 * HJT_OUTSIDE is a warning: the value was written, following the out-of-domain policy. */
typedef enum hjt_status {
  HJT_OK = 0,
  HJT_OUTSIDE = 1,
  HJT_ERR_ARGUMENT = -1,     /* NULL pointer, bad index or option, non-finite or huge number */
  HJT_ERR_IO = -2,           /* the file could not be opened, sized or mapped */
  HJT_ERR_NO_MEMORY = -3,    /* allocation failed (open, cache, controller, automaton, decoder) or
                                an open over hjt_open_options.max_memory */
  HJT_ERR_TRUNCATED = -4,    /* shorter than its header says */
  HJT_ERR_MAGIC = -5,        /* not a .hjt file */
  HJT_ERR_VERSION = -6,      /* a format major version this runtime does not read */
  HJT_ERR_ENDIAN = -7,       /* written with the other byte order */
  HJT_ERR_HEADER_HASH = -8,  /* header or section table corrupted */
  HJT_ERR_CHECKSUM = -9,     /* a section payload corrupted */
  HJT_ERR_LAYOUT = -10,      /* an absurd or inconsistent size, offset, count or shape */
  HJT_ERR_CODEC = -11,       /* a codec this runtime cannot decode */
  HJT_ERR_MISSING = -12,     /* a required section is absent */
  HJT_ERR_ALIGNMENT = -13    /* a caller buffer that is not 8-byte aligned */
} hjt_status;

const char* hjt_status_message(hjt_status status);

typedef struct hjt_table hjt_table;

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* HJTAB_HJT_TYPES_H */
