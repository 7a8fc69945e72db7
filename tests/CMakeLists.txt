# Shared helper: every test executable links GoogleTest and knows where the
# repository (golden files, data/, ../shared) lives.
function(nlbtc_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main nlbtc_warnings)
  target_compile_definitions(${name} PRIVATE
    NLBTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    NLBTC_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" DISCOVERY_TIMEOUT 60)
endfunction()

foreach(suite diagnostics io grammar schema sema codegen dataset gen text nn frontend eval cli)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt")
    add_subdirectory(${suite})
  endif()
endforeach()

if(NLBTC_BUILD_FUZZ AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt")
  add_subdirectory(fuzz)
endif()
