// The opaque hjt_table: everything a query needs, resolved and validated once at open.
#pragma once
#include <cstddef>
#include <cstdint>

#include "hjtab/hjt_layout.h"
#include "hjtab/hjtab.h"

namespace hjtab::detail {

struct RuntimeAxis {
  double lo, hi, spacing, inv_spacing;
  std::uint32_t n;
  bool periodic;
  char name[HJT_NAME_SIZE + 1];
  char unit[HJT_UNIT_SIZE + 1];
};

struct ValueArray {
  const void* data;
  std::uint32_t codec;  // HJT_CODEC_RAW_F64 or HJT_CODEC_RAW_F32
};

}  // namespace hjtab::detail

struct hjt_table {
  const unsigned char* base;
  std::size_t size;          // bytes of the container (header's file_size)
  void* mapping;             // non-null when hjt_open mapped the file
  std::size_t mapping_size;
  std::uint32_t ndim;
  double outside_slope;
  hjtab::detail::RuntimeAxis axes[HJT_MAX_DIMS];
  std::uint64_t strides[HJT_MAX_DIMS];
  std::uint64_t node_count;
  std::uint32_t situation_count;
  std::uint32_t param_count;
  char (*param_names)[HJT_NAME_SIZE + 1];  // param_count entries
  double* params;                          // situation_count * param_count
  hjtab::detail::ValueArray* values;       // situation_count entries
  hjt_section_entry* sections;             // copied, so reads are aligned
  std::uint32_t section_count;
  const char* metadata;
  std::size_t metadata_length;
};
