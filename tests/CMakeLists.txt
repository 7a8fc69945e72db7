# Shared helper: every test executable links GoogleTest and knows where the
# repository (golden files, data/) lives.
function(nlbtc_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main nlbtc_warnings)
  # Tests that run a built program put NLBTC_TEST_EMULATOR in front of it
  # (qemu when cross-compiling: CMAKE_CROSSCOMPILING_EMULATOR, empty otherwise).
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " emulator)
  if(emulator)
    string(APPEND emulator " ")
  endif()
  target_compile_definitions(${name} PRIVATE
    NLBTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    NLBTC_BINARY_DIR="${PROJECT_BINARY_DIR}"
    NLBTC_TEST_EMULATOR="${emulator}")
  gtest_discover_tests(${name} WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" DISCOVERY_TIMEOUT 60)
endfunction()

foreach(suite diagnostics io resources grammar schema sema codegen dataset gen text nn frontend control compiler eval server speech cli)
  add_subdirectory(${suite})
endforeach()

if(NLBTC_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
