/* On-disk layout of the .hjt container, version 1 (docs/format.md is the prose specification).
 * Owned by the runtime; formats/ includes it to write, so the reader and the writer cannot drift. */
#ifndef HJTAB_HJT_LAYOUT_H
#define HJTAB_HJT_LAYOUT_H

#include <stdint.h>

#include "hjtab/hjt_types.h" /* HJT_MAX_DIMS, HJT_CLOUD_MAX_CONTROLS, HJT_CLOUD_MAX_SEGMENTS */

#ifdef __cplusplus
extern "C" {
#endif

/* All multi-byte integers and floats are little-endian IEEE-754; structs have no implicit padding. */

#define HJT_MAGIC_BYTES "\x89HJT\r\n\x1a\n" /* 8 bytes: high bit, name, CRLF, EOF, LF catch mangling */
#define HJT_MAGIC_SIZE 8
#define HJT_FORMAT_MAJOR 1
#define HJT_FORMAT_MINOR 0
#define HJT_ENDIAN_TAG 0x01020304u /* reads as 0x04030201 on a byte-swapped file */
#define HJT_ALIGNMENT 64           /* every payload offset is a multiple of this */
#define HJT_MAX_SECTIONS 65536u    /* a larger count is refused as absurd */
#define HJT_NAME_SIZE 32
#define HJT_UNIT_SIZE 16
#define HJT_NO_SITUATION 0xFFFFFFFFu
#define HJT_MAX_SITUATIONS (1u << 24) /* situations a reader accepts; writers refuse more */
#define HJT_MAX_METADATA_BYTES (1ull << 30) /* decoded size a zstd METADATA section may declare */

/* File header, at offset 0. header_hash covers these 64 bytes (with header_hash read as zero)
 * followed by the whole section table, so any flipped byte in either is detected. */
typedef struct hjt_file_header {
  uint8_t magic[HJT_MAGIC_SIZE];
  uint16_t format_major;
  uint16_t format_minor;
  uint32_t endian_tag;
  uint32_t header_size;        /* sizeof(hjt_file_header) = 64 */
  uint32_t section_entry_size; /* sizeof(hjt_section_entry) = 48 */
  uint32_t section_count;
  uint32_t required_flags;     /* features a reader must understand: an unknown bit is refused */
  uint64_t section_table_offset;
  uint64_t file_size; /* total bytes; a shorter file is truncated */
  uint64_t header_hash;
  uint32_t optional_flags; /* features a reader may ignore: unknown bits are ignored */
  uint32_t reserved;       /* 0 */
} hjt_file_header;
/* Flags defined by this version (none yet): a later minor version adds a required flag when an
 * older reader would misread the file, an optional one when it may safely ignore the feature. */
#define HJT_REQUIRED_FLAGS_KNOWN 0u
#define HJT_OPTIONAL_FLAGS_KNOWN 0u

/* Section types. */
enum {
  HJT_SECTION_METADATA = 1,   /* UTF-8 JSON, codec NONE, or ZSTD (a frame of it, docs/format.md) */
  HJT_SECTION_GRID = 2,       /* hjt_grid_header + ndim hjt_axis_record, codec NONE */
  HJT_SECTION_SITUATIONS = 3, /* hjt_situations_header + names + values, codec NONE */
  HJT_SECTION_VALUES = 4,     /* one per situation: the value table, codec says how it is stored */
  HJT_SECTION_CLOUD = 5       /* attainable-set cloud (runtime issue) */
};

/* Codecs of a section's payload. */
enum {
  HJT_CODEC_NONE = 0,    /* structured bytes as described by the section type */
  HJT_CODEC_RAW_F64 = 1, /* grid-sized array of float64, row-major, last axis fastest */
  HJT_CODEC_RAW_F32 = 2, /* grid-sized array of float32, row-major, last axis fastest */
  /* Compressed VALUES codecs (docs/format.md, "Compressed codecs"). The runtime decodes TILED,
   * BLOCKQ and TT, and ZFP when built with HJTAB_RUNTIME_ZFP; otherwise ZFP and ZSTD are
   * archival: they open, but hjt_value answers HJT_ERR_CODEC. */
  HJT_CODEC_TILED = 16,  /* hjt_tiled_header, tile index, range-coded interpolation residuals */
  HJT_CODEC_BLOCKQ = 17, /* hjt_blockq_header, block index, bit-packed quantised blocks */
  HJT_CODEC_TT = 18,     /* hjt_tt_header, tensor-train cores (float64) */
  HJT_CODEC_ZFP = 19,    /* hjt_zfp_header, block index, libzfp fixed-accuracy streams */
  HJT_CODEC_ZSTD = 20    /* zstd frame of the RAW_F64 bytes (lossless) */
};

/* TILED payload: this header; tile_count + 1 uint64 offsets (from the payload start; the last is
 * the payload length); the tiles in row-major tile order. Each tile: one mode byte (predictor,
 * step scheme), then a binary range-coded stream of quantised residuals. */
typedef struct hjt_tiled_header {
  uint32_t ndim;
  uint32_t tile_count;
  uint32_t tile[HJT_MAX_DIMS]; /* tile edge in nodes per axis (0 beyond ndim); edge tiles clipped */
  double step;                 /* quantisation step, 2 eps (slightly less, see docs) */
  uint32_t wrap_axes;          /* bit k: axis k is periodic, predictions wrap around it where a
                                  tile covers all of its 2^j nodes (docs/format.md) */
  uint32_t flags;              /* HJT_TILED_PRIOR; 0 in hjt_zfp_header */
  uint64_t reserved;           /* 0 */
} hjt_tiled_header;
/* TILED flag: a range-coded prior of the residual model lies between the tile index and the first
 * tile; every tile's adaptive model starts from it instead of from even odds. */
#define HJT_TILED_PRIOR 1u
/* TILED flag: a two-layer payload (docs/format.md, "Layered"). The nodes whose indices are all even
 * (the coarse layer) are coded once, as one stream, and decoded at open; each tile ("brick", even
 * edges) then codes only its other nodes, predicted from the coarse layer beyond its faces too.
 * After the header: hjt_tiled_layers, the coarse stream, the brick index (one LEB128 byte length
 * per brick), the prior (HJT_TILED_PRIOR) and the brick streams in row-major brick order. */
#define HJT_TILED_LAYERED 2u
typedef struct hjt_tiled_layers {
  uint64_t coarse_length; /* bytes of the coarse stream (mode byte + range-coded residuals) */
  uint64_t index_length;  /* bytes of the brick index */
  uint64_t prior_length;  /* bytes of the prior; 0 without HJT_TILED_PRIOR */
  uint64_t reserved;
} hjt_tiled_layers;

/* BLOCKQ payload: this header; block_count uint32 offsets (from the payload start); block records
 * (float32 base, uint8 bits, then node-count * bits packed LSB-first); 8 zero bytes of padding. */
typedef struct hjt_blockq_header {
  uint32_t ndim;
  uint32_t block_count;
  uint32_t block[HJT_MAX_DIMS]; /* block edge in nodes per axis; edge blocks are clipped */
  double step;
  uint64_t reserved[2];
} hjt_blockq_header;
#define HJT_BLOCKQ_RAW_BITS 64 /* a block stored as float64 values instead of quantised */

/* TT payload: this header, then for each axis k the core, n_k x rank[k] x rank[k+1] float64,
 * index-major ([i][a][b]). V(i_0..i_d-1) = G_0[i_0] G_1[i_1] ... (rank[0] = rank[ndim] = 1). */
#define HJT_TT_MAX_RANK 256
typedef struct hjt_tt_header {
  uint32_t ndim;
  uint32_t reserved;
  uint32_t rank[HJT_MAX_DIMS + 1];
  uint32_t reserved2;
} hjt_tt_header;

/* ZFP payload: this header; block_count + 1 uint64 offsets; one zfp stream per block
 * (zfp_stream_set_accuracy(tolerance), no zfp header; block extents as BLOCKQ). */
typedef struct hjt_zfp_header {
  uint32_t ndim;
  uint32_t block_count;
  uint32_t block[HJT_MAX_DIMS];
  double tolerance;
  uint64_t reserved[2];
} hjt_zfp_header;

/* One entry of the section table. */
typedef struct hjt_section_entry {
  uint32_t type;
  uint32_t codec;
  uint32_t situation; /* index for VALUES sections, HJT_NO_SITUATION otherwise */
  uint32_t flags;     /* reserved, 0 (a reader refuses another value) */
  uint64_t offset;    /* from the start of the file, multiple of HJT_ALIGNMENT */
  uint64_t length;    /* stored payload bytes */
  uint64_t decoded_length; /* bytes once decoded (= length for uncompressed codecs) */
  uint64_t hash;           /* XXH64 of the stored payload, seed 0 */
} hjt_section_entry;

/* GRID payload: this header, then ndim axis records. */
typedef struct hjt_grid_header {
  uint32_t ndim;
  uint32_t flags;           /* reserved, 0 (a reader refuses another value) */
  double outside_slope;     /* out-of-domain penalty per unit of distance (see docs/format.md) */
} hjt_grid_header;

#define HJT_AXIS_PERIODIC 1u

typedef struct hjt_axis_record {
  double lo;
  double hi; /* a periodic axis excludes hi: spacing (hi - lo) / n; otherwise (hi - lo) / (n - 1) */
  uint32_t n;
  uint32_t flags; /* HJT_AXIS_PERIODIC */
  char name[HJT_NAME_SIZE]; /* NUL-padded UTF-8 */
  char unit[HJT_UNIT_SIZE]; /* NUL-padded UTF-8 */
} hjt_axis_record;

/* SITUATIONS payload: this header, then param_count names (HJT_NAME_SIZE bytes each), then
 * count * param_count float64 parameter values, situation-major. */
typedef struct hjt_situations_header {
  uint32_t count;
  uint32_t param_count;
} hjt_situations_header;


/* CLOUD payload (docs/format.md, "CLOUD section"): this header, family_dim family axes, the
 * control alphabet (alphabet_size * control_dim f64), then cloud_count clouds, each: endpoints
 * (state_dim * point_count f64, state-major), running cost (point_count f64), the alphabet index of
 * every segment (point_count * segment_count u32, padded to 8 bytes), and when ras_steps > 0 the
 * constant-control states at k * horizon / ras_steps, k = 1..ras_steps (alphabet_size * ras_steps *
 * state_dim f64, alphabet-major), then drift_count drift vectors (state_dim f64 each). Codec NONE. */
#define HJT_CLOUD_MAX_FAMILY 4
#define HJT_CLOUD_SE2 1u       /* endpoints are rotated by psi and translated by (x, y) */
#define HJT_CLOUD_TRANSLATE 2u /* endpoints are offsets added to every state coordinate */

typedef struct hjt_cloud_header {
  uint32_t state_dim;     /* 1..HJT_MAX_DIMS */
  uint32_t control_dim;   /* 1..HJT_CLOUD_MAX_CONTROLS */
  uint32_t point_count;   /* points per cloud, >= 1 */
  uint32_t segment_count; /* switches + 1, 1..HJT_CLOUD_MAX_SEGMENTS */
  uint32_t alphabet_size; /* controls in Omega_eps, >= 1 */
  uint32_t ras_steps;     /* N_T intermediate samples stored (0: none) */
  uint32_t family_dim;    /* 0..HJT_CLOUD_MAX_FAMILY */
  uint32_t cloud_count;   /* product of the family axes' n (1 when family_dim = 0) */
  uint32_t flags;         /* HJT_CLOUD_SE2 or HJT_CLOUD_TRANSLATE */
  int32_t se2_axes[3];    /* state indices of x, y, psi (SE2), -1 otherwise */
  double horizon;         /* Delta [s] */
  double reference[HJT_MAX_DIMS]; /* reference state; family coordinates vary per cloud */
  /* Uniform drifts (a current): 0 none, 1 for every situation, or the table's situation count.
   * The controller adds drift * t to every state reached after time t (docs/format.md). */
  uint32_t drift_count;
  uint32_t reserved;
} hjt_cloud_header;

/* A family axis: cloud c's reference has state[state_index] = lo + i (hi - lo) / (n - 1). Clouds
 * are ordered row-major over the family axes, the last fastest. */
typedef struct hjt_cloud_family_axis {
  uint32_t state_index;
  uint32_t n; /* >= 1; n = 1 uses lo */
  double lo, hi;
} hjt_cloud_family_axis;

#ifdef __cplusplus
} /* extern "C" */
#endif

#ifdef __cplusplus
static_assert(sizeof(hjt_cloud_header) == 128, "hjt_cloud_header must be 128 bytes");
static_assert(sizeof(hjt_cloud_family_axis) == 24, "hjt_cloud_family_axis must be 24 bytes");
static_assert(sizeof(hjt_file_header) == 64, "hjt_file_header must be 64 bytes");
static_assert(sizeof(hjt_section_entry) == 48, "hjt_section_entry must be 48 bytes");
static_assert(sizeof(hjt_grid_header) == 16, "hjt_grid_header must be 16 bytes");
static_assert(sizeof(hjt_axis_record) == 72, "hjt_axis_record must be 72 bytes");
static_assert(sizeof(hjt_situations_header) == 8, "hjt_situations_header must be 8 bytes");
static_assert(sizeof(hjt_tiled_header) == 64, "hjt_tiled_header must be 64 bytes");
static_assert(sizeof(hjt_tiled_layers) == 32, "hjt_tiled_layers must be 32 bytes");
static_assert(sizeof(hjt_blockq_header) == 64, "hjt_blockq_header must be 64 bytes");
static_assert(sizeof(hjt_tt_header) == 48, "hjt_tt_header must be 48 bytes");
static_assert(sizeof(hjt_zfp_header) == 64, "hjt_zfp_header must be 64 bytes");
#endif

#endif /* HJTAB_HJT_LAYOUT_H */
