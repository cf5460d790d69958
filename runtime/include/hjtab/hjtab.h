/* hjtab onboard runtime: open a .hjt table (mmap or caller buffer) and query values.
 * C99 API, no dependency beyond libc/libm, no exceptions, no allocation after open. */
#ifndef HJTAB_HJTAB_H
#define HJTAB_HJTAB_H

#include <stddef.h>
#include <stdint.h>

#include "hjtab/hjt_types.h" /* hjt_status, hjt_table, the API's array sizes */

#ifdef __cplusplus
extern "C" {
#endif

/* Opens and fully validates a file (every checksum is verified here, once). Returns NULL on error.
 * `status` may be NULL. hjt_open_ex also writes a one-line detail (which section, which field). */
hjt_table* hjt_open(const char* path, hjt_status* status);
hjt_table* hjt_open_ex(const char* path, hjt_status* status, char* detail, size_t detail_size);
/* The buffer must stay valid and unchanged until hjt_close; it is never written. */
hjt_table* hjt_open_buffer(const void* data, size_t size, hjt_status* status);
hjt_table* hjt_open_buffer_ex(const void* data, size_t size, hjt_status* status, char* detail,
                              size_t detail_size);
/* Limits of an open, for files from untrusted sources. Everything hjt_open allocates (the section
 * table, per-situation state, decoded coarse layers of layered TILED payloads, brick indexes,
 * priors, the shared tile cache) is summed from the declared sizes before anything is allocated
 * or decoded; a file over max_memory is refused with HJT_ERR_NO_MEMORY. Zero-initialise the
 * struct: a zero field takes its default. */
#define HJT_DEFAULT_OPEN_MEMORY (1ULL << 30) /* 1 GiB */
typedef struct hjt_open_options {
  uint64_t max_memory; /* bytes hjt_open may allocate; 0: HJT_DEFAULT_OPEN_MEMORY */
  uint64_t reserved[3]; /* 0 */
} hjt_open_options;
/* hjt_open_ex / hjt_open_buffer_ex with options (NULL: the defaults, as the calls above). */
hjt_table* hjt_open_with(const char* path, const hjt_open_options* options, hjt_status* status,
                         char* detail, size_t detail_size);
hjt_table* hjt_open_buffer_with(const void* data, size_t size, const hjt_open_options* options,
                                hjt_status* status, char* detail, size_t detail_size);
void hjt_close(hjt_table* table);

/* Shape. */
typedef struct hjt_axis_info {
  const char* name;
  const char* unit;
  double lo, hi, spacing;
  uint32_t n;
  int periodic;
} hjt_axis_info;

uint32_t hjt_ndim(const hjt_table* table);
hjt_status hjt_axis(const hjt_table* table, uint32_t axis, hjt_axis_info* info);
/* Penalty per unit of distance outside the grid's box (see hjt_value). */
double hjt_outside_slope(const hjt_table* table);
uint32_t hjt_situation_count(const hjt_table* table);
uint32_t hjt_param_count(const hjt_table* table);
const char* hjt_param_name(const hjt_table* table, uint32_t param); /* NULL when out of range */
hjt_status hjt_situation_params(const hjt_table* table, uint32_t situation, double* params);
/* The metadata JSON text (not NUL-terminated), for tools; the runtime itself never parses it.
 * NULL (length 0) when the METADATA section is zstd-compressed (codec HJT_CODEC_ZSTD, written by
 * `hjtab compress`): tools decompress it from hjt_section (hjtab::formats::metadata_text). */
const char* hjt_metadata(const hjt_table* table, size_t* length);

/* Raw view of a section, for tools that decode further (formats/, compress/). */
typedef struct hjt_section_view {
  uint32_t type, codec, situation;
  const void* data;
  uint64_t length, decoded_length;
} hjt_section_view;
uint32_t hjt_section_count(const hjt_table* table);
hjt_status hjt_section(const hjt_table* table, uint32_t index, hjt_section_view* view);
/* The name of a codec id ("raw-f64", "tiled", ...: the runtime's codec table), NULL if unknown. */
const char* hjt_codec_name(uint32_t codec);

/* Value at a state x (hjt_ndim entries) by multilinear interpolation. Periodic axes wrap. Outside
 * a non-periodic axis the state is clamped to the box, the grid's outside_slope times the distance
 * to the box is added, and HJT_OUTSIDE is returned with the value written (HJT_ERR_ARGUMENT, nothing
 * written, where that sum overflows a double). Thread-safe. */
hjt_status hjt_value(const hjt_table* table, uint32_t situation, const double* x, double* value);

/* Compressed tables (docs/compression.md). TILED situations are served from decoded-tile caches:
 * hjt_open allocates a shared one of at least HJT_DEFAULT_CACHE_SLOTS tiles and at least 1 MiB of
 * decoded values (64 layered 8x8x32 bricks), which hjt_value uses behind a priority-inheritance
 * mutex (thread-safe, never spins; threads take turns). For parallel queries give each thread
 * its own cache, created before the control loop; hjt_value_cached then takes no lock and
 * allocates nothing. A cache is used by one thread at a time and belongs to one table. */
#define HJT_DEFAULT_CACHE_SLOTS 8
typedef struct hjt_cache hjt_cache;
hjt_cache* hjt_cache_create(const hjt_table* table, uint32_t slots); /* NULL on failure */
void hjt_cache_destroy(hjt_cache* cache);
hjt_status hjt_value_cached(const hjt_table* table, hjt_cache* cache, uint32_t situation,
                            const double* x, double* value);
/* Tile lookups served without decoding, and tiles decoded, since the cache was created. */
void hjt_cache_stats(const hjt_cache* cache, uint64_t* hits, uint64_t* decodes);
const hjt_cache* hjt_shared_cache(const hjt_table* table); /* NULL without TILED situations */

/* Every node of a situation, decoded (row-major, last axis fastest), for tools: `count` must be
 * the grid's node count. HJT_ERR_CODEC for codecs the runtime does not decode (ZFP, ZSTD). */
uint64_t hjt_node_count(const hjt_table* table);
hjt_status hjt_decode_values(const hjt_table* table, uint32_t situation, double* out, uint64_t count);
/* The same for a bare VALUES payload of a grid with the given shape (ndim node counts), so the
 * offline encoder verifies its output with the very decoder the vehicle runs. */
hjt_status hjt_decode_payload(uint32_t codec, const void* payload, uint64_t length, uint32_t ndim,
                              const uint32_t* shape, double* out);

#ifdef __cplusplus
} /* extern "C" */
#endif

#include "hjtab/hjt_controller.h" /* attainable-set MPC over the same tables (no cycle: it
                                      includes hjt_types.h, not this file) */

#endif /* HJTAB_HJTAB_H */
