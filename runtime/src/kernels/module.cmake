# Compute kernels: reference (oracle) + fast kernels per ISA, chosen at load.
set(_k ${CMAKE_CURRENT_LIST_DIR})
target_sources(hndp_runtime PRIVATE
  ${_k}/reference.cpp ${_k}/packing.cpp ${_k}/dispatch.cpp ${_k}/fast_portable.cpp)
# The fast kernels are written with vector extensions: let a*b+c become FMA;
# -Wno-psabi: 64-byte vectors only cross internal, inlined functions.
set_source_files_properties(${_k}/fast_portable.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast;-Wno-psabi")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(hndp_runtime PRIVATE ${_k}/fast_avx2.cpp ${_k}/fast_avx512.cpp)
  set_source_files_properties(${_k}/fast_avx2.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=fast;-Wno-psabi")
  set_source_files_properties(${_k}/fast_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx2;-mfma;-ffp-contract=fast;-mprefer-vector-width=512")
  target_compile_definitions(hndp_runtime PRIVATE HNDP_KERNELS_X86=1)
else()
  target_compile_definitions(hndp_runtime PRIVATE HNDP_KERNELS_X86=0)
endif()
unset(_k)
