find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test file, so a reader finds a module's tests by name and a
# broken file does not hide the others.
file(GLOB VELA_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(test_source ${VELA_TEST_SOURCES})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source} data_dir.cpp)
  target_include_directories(${test_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src
                             ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${test_name} PRIVATE VELA_DEFAULT_DATA_DIR="${VELA_DEFAULT_DATA_DIR}"
                             VELA_CLI_PATH="$<TARGET_FILE:vela_cli>")
  target_link_libraries(${test_name} PRIVATE vela vela_flags GTest::gtest_main)
  # Tests that run the tool (they name VELA_CLI_PATH) need it built first.
  file(READ ${test_source} test_text)
  string(FIND "${test_text}" "VELA_CLI_PATH" uses_cli)
  if(NOT uses_cli EQUAL -1)
    add_dependencies(${test_name} vela_cli)
  endif()
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()
