# Per-ISA kernel translation units: each is compiled with its own flags and
# explicitly instantiates the kernels for one instruction set (see simd/README.md).
set(VELA_SIMD_DIR ${CMAKE_CURRENT_LIST_DIR})
set(VELA_ISA_SOURCES
    ${VELA_SIMD_DIR}/kernels_scalar.cpp
    ${VELA_SIMD_DIR}/kernels_sse2.cpp
    ${VELA_SIMD_DIR}/kernels_sse41.cpp
    ${VELA_SIMD_DIR}/kernels_avx2.cpp
    ${VELA_SIMD_DIR}/kernels_avx512.cpp)
set_source_files_properties(${VELA_SIMD_DIR}/kernels_sse2.cpp PROPERTIES COMPILE_OPTIONS "-msse2")
set_source_files_properties(${VELA_SIMD_DIR}/kernels_sse41.cpp PROPERTIES COMPILE_OPTIONS "-msse4.1")
set_source_files_properties(${VELA_SIMD_DIR}/kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
set_source_files_properties(${VELA_SIMD_DIR}/kernels_avx512.cpp PROPERTIES COMPILE_OPTIONS
                            "-mavx512f;-mavx512cd;-mavx512bw;-mavx512dq;-mavx512vl")
# gcc 12 warns falsely (maybe-uninitialized) about _mm512_undefined_ps inside its own
# avx512fintrin.h, and about `fq` in xsimd's rem_pio2 under the sanitizers; and
# (uninitialized) about _mm512_undefined_pd / _ps under the double intrinsics
# _mm512_sqrt_pd and _mm512_cvtpd_ps, in the AVX-512 file only. clang does not know
# the first option, hence the compiler test.
set_property(SOURCE ${VELA_ISA_SOURCES} APPEND PROPERTY COMPILE_OPTIONS
             "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
set_property(SOURCE ${VELA_SIMD_DIR}/kernels_avx512.cpp APPEND PROPERTY COMPILE_OPTIONS
             "$<$<CXX_COMPILER_ID:GNU>:-Wno-uninitialized>")
# Unoptimised, gcc emits xsimd's and the standard library's small non-arch templates
# (xsimd::constants::pio2<float>, std::numeric_limits<float>::infinity, ...) out of line
# in every ISA object under one name: the linker would keep one copy, maybe VEX-encoded,
# for all ISAs. Optimised, they are inlined; so the ISA objects are optimised even in
# Debug builds (tests/test_isa_symbols.cpp checks the result).
set_property(SOURCE ${VELA_ISA_SOURCES} APPEND PROPERTY COMPILE_OPTIONS "$<$<CONFIG:Debug>:-O2>")
target_sources(vela PRIVATE ${VELA_ISA_SOURCES} ${VELA_SIMD_DIR}/dispatch.cpp ${VELA_SIMD_DIR}/cpu_features.cpp)
# tests/test_isa_symbols.cpp runs nm on libvela.a and fails if a weak symbol is
# defined by two of these objects (or by one of them and any other member).
