cmake_minimum_required(VERSION 3.25)
project(vela VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VELA_WERROR "Treat warnings as errors" OFF)
option(VELA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VELA_PROFILE "Keep symbols and frame pointers for perf / callgrind" OFF)
option(VELA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VELA_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(VELA_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)

include(GNUInstallDirs)
find_package(Threads REQUIRED)
# xsimd 8.1 links a target `xtl` that Debian does not install: an empty one stands in.
if(NOT TARGET xtl)
  add_library(xtl INTERFACE)
endif()
find_package(xsimd 8.1 REQUIRED)

set(VELA_DEFAULT_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Shared motion-capture data, used when VELA_DATA_DIR is not set in the environment")

# Flags for every vela target. Contraction is off so that scalar arithmetic is the
# same on every ISA (the chained codec depends on it); kernels fuse explicitly.
add_library(vela_flags INTERFACE)
# -Wno-restrict: g++ 12 reports impossible overlaps in std::string concatenation
# (GCC bug 105329) in inlined library code, in tests and sources alike.
# -fno-semantic-interposition: the library is built position independent, and without
# it g++ may not inline a global function into its own translation unit (a shared
# library could replace it), which costs the key decoders a call per small helper.
# -mmemset-strategy: g++'s generic tuning clears structs of 128-512 bytes (a key's
# RotationSegment) with `rep stos`, whose start-up took a quarter of the key decoders'
# time on the Intel Xeon of bench/HISTORY.md; vector stores instead (keyframe and
# velocity keys decoded 14-16 % faster, random access 9-10 %).
target_compile_options(vela_flags INTERFACE -Wall -Wextra -Wpedantic -ffp-contract=off
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict -fno-semantic-interposition -mmemset-strategy=vector_loop:512:noalign,libcall:-1:noalign>
                       $<$<BOOL:${VELA_WERROR}>:-Werror>)
if(VELA_SANITIZE)
  # g++ 12 with -fsanitize=address reports maybe-uninitialized falsely inside the
  # standard library (std::regex, std::function); the Release build keeps the warning.
  target_compile_options(vela_flags INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all
                         -fno-omit-frame-pointer $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  target_link_options(vela_flags INTERFACE -fsanitize=address,undefined)
endif()
if(VELA_PROFILE)
  target_compile_options(vela_flags INTERFACE -g -fno-omit-frame-pointer)
endif()
if(VELA_BUILD_FUZZ)
  # Coverage for libFuzzer and sanitizers in the library; fuzz/ links the fuzzer runtime.
  # UB aborts instead of printing and going on, so that libFuzzer reports it.
  target_compile_options(vela_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  target_link_options(vela_flags INTERFACE -fsanitize=address,undefined)
endif()

# ---- the library ------------------------------------------------------------
file(GLOB VELA_SOURCES CONFIGURE_DEPENDS
     src/io/*.cpp src/reference/*.cpp src/quant/*.cpp src/codec/*.cpp src/runtime/*.cpp)
add_library(vela STATIC ${VELA_SOURCES})
add_library(vela::vela ALIAS vela)
include(simd/simd.cmake)  # per-ISA kernel translation units and the dispatcher
target_include_directories(vela PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
# xsimd is header-only and private: take its include path, not its link interface.
target_include_directories(vela SYSTEM PRIVATE $<TARGET_PROPERTY:xsimd,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(vela PUBLIC Threads::Threads PRIVATE $<BUILD_INTERFACE:vela_flags>)
set_target_properties(vela PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ---- the command-line tool ----------------------------------------------------
file(GLOB VELA_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(vela_cli ${VELA_CLI_SOURCES})
set_target_properties(vela_cli PROPERTIES OUTPUT_NAME vela)
target_include_directories(vela_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(vela_cli PRIVATE VELA_DEFAULT_DATA_DIR="${VELA_DEFAULT_DATA_DIR}")
target_link_libraries(vela_cli PRIVATE vela vela_flags)

# ---- tests, benchmarks, fuzzers -----------------------------------------------
if(VELA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VELA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(VELA_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- install: library, headers, tool, CMake package ---------------------------
install(TARGETS vela EXPORT velaTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS vela_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/vela DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT velaTargets NAMESPACE vela:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vela)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/velaConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/velaConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vela)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/velaConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/velaConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/velaConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vela)
