# hjtab::coding: what the TILED encoder (compress/) and the runtime's decoder share, and the
# floating-point rule their bit-exactness rests on. Headers: the node order and predictors
# (interp_order.h), the layered brick order (brick_order.h), the range coder's model
# (range_decoder.h). Every file compiled with this target gets -ffp-contract=off: the decoder
# must repeat the encoder's float64 operations exactly, with no fused multiply-add contraction
# (GCC contracts by default where the target has FMA: -march=native, ARM). Included by
# runtime/CMakeLists.txt and by the standalone fuzz project (tests/fuzz), so one definition.
if(NOT TARGET hjtab_coding)
  add_library(hjtab_coding INTERFACE)
  target_include_directories(hjtab_coding INTERFACE ${CMAKE_CURRENT_LIST_DIR}/include)
  target_compile_options(hjtab_coding INTERFACE -ffp-contract=off)
  add_library(hjtab::coding ALIAS hjtab_coding)
endif()
