# libFuzzer targets (configure with CXX=clang++ and -DVELA_BUILD_FUZZ=ON; run them
# with fuzz/run.sh BUILD_DIR SECONDS). The vela library itself is instrumented by
# the VELA_BUILD_FUZZ block of the top-level CMakeLists.txt.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VELA_BUILD_FUZZ needs clang++ (libFuzzer); configure with CXX=clang++")
endif()

# One target per reader, each from fuzz/<target>.cpp. Keep this list in step with
# TARGETS in fuzz/run.sh. (The .vela loader's target, fuzz_vela_loader, goes here.)
set(VELA_FUZZ_TARGETS fuzz_acl_sjson fuzz_bvh fuzz_vela_loader)

foreach(target ${VELA_FUZZ_TARGETS})
  add_executable(${target} ${target}.cpp)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${target} PRIVATE vela vela_flags)
endforeach()
