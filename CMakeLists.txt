cmake_minimum_required(VERSION 3.25)
project(nlbtc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(NLBTC_SANITIZE "Build everything with -fsanitize=address,undefined" OFF)
option(NLBTC_SANITIZE_THREAD "Build everything with -fsanitize=thread (not with NLBTC_SANITIZE)" OFF)
option(NLBTC_WERROR "Make warnings in nlbtc's own code errors (CI turns this on)" OFF)
# Tests, benchmarks and fuzz targets are for working on nlbtc itself: a project
# that adds nlbtc with add_subdirectory/FetchContent does not build them.
option(NLBTC_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL})
option(NLBTC_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(NLBTC_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
if(NOT PROJECT_IS_TOP_LEVEL)
  set(NLBTC_BUILD_TESTS OFF)
  set(NLBTC_BUILD_BENCH OFF)
  set(NLBTC_BUILD_FUZZ OFF)
endif()
include(GNUInstallDirs)

# Every dependency is a Debian package; nothing is downloaded at build time.
find_package(BISON 3.8 REQUIRED)
find_package(FLEX 2.6 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tinyxml2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
# Optional (issue 11): the real BehaviorTree.CPP 4, for `nlbtc run` and the tests
# that load and tick nlbtc's XML in it. Not a Debian package: ROS 2's
# ros-<distro>-behaviortree-cpp or a source build; point CMAKE_PREFIX_PATH at it.
# (4.x installs no version file, so no version is asked for; the package name
# itself is 4's: 3.x was behaviortree_cpp_v3.)
find_package(behaviortree_cpp QUIET)
if(behaviortree_cpp_FOUND AND TARGET BT::behaviortree_cpp)
  set(NLBTC_HAVE_BTCPP ON)
  message(STATUS "BehaviorTree.CPP found (${behaviortree_cpp_DIR}): building nlbtc run and its tests")
else()
  set(NLBTC_HAVE_BTCPP OFF)
  message(STATUS "BehaviorTree.CPP not found: nlbtc run and the real-library tests are left out")
endif()

if(NLBTC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(NLBTC_SANITIZE_THREAD)
  if(NLBTC_SANITIZE)
    message(FATAL_ERROR "ThreadSanitizer cannot be combined with AddressSanitizer: pick one")
  endif()
  add_compile_options(-fsanitize=thread)
  add_link_options(-fsanitize=thread)
endif()

# Warnings on our own code only (generated parser code turns them off per
# file). They are build flags, never usage requirements of the installed
# libraries, hence BUILD_INTERFACE; -Werror only where asked (CI), so a newer
# compiler's new warning does not break someone else's build.
add_library(nlbtc_warnings INTERFACE)
target_compile_options(nlbtc_warnings INTERFACE "$<BUILD_INTERFACE:-Wall;-Wextra>")
if(NLBTC_WERROR)
  target_compile_options(nlbtc_warnings INTERFACE "$<BUILD_INTERFACE:-Werror>")
endif()
# GCC 12 at -O2/-O3 reports -Wrestrict on plain std::string concatenation
# inside libstdc++ (GCC bug 105329, fixed in 13); it is not about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(nlbtc_warnings INTERFACE "$<BUILD_INTERFACE:-Wno-restrict>")
endif()
# A unity build (CI's sanitizer and aarch64 builds, for compile time) makes every source an #include of a
# generated file, and GCC's -Wsubobject-linkage, meant for types defined in headers, then fires on every class
# that uses a type of its source's anonymous namespace (gtest TEST_F fixtures, Server::Impl). The plain build,
# README's and CI's first, keeps the check.
if(CMAKE_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(nlbtc_warnings INTERFACE "$<BUILD_INTERFACE:-Wno-subobject-linkage>")
endif()
# Sanitizer instrumentation defeats GCC's flow analysis: -Wmaybe-uninitialized
# then fires inside libstdc++ (std::regex, std::function) in code that builds
# cleanly without it. The sanitizers themselves check what the warning guesses.
if(NLBTC_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(nlbtc_warnings INTERFACE "$<BUILD_INTERFACE:-Wno-maybe-uninitialized>")
endif()

add_subdirectory(src)

# ---------------------------------------------------------------- the package
# The libraries another project links after find_package(nlbtc), each as
# nlbtc::<name>; a new stage library is one more name here. nlbtc::nlbtc links
# all of them.
set(NLBTC_EXPORTED_LIBRARIES
  nlbtc_diagnostics nlbtc_io nlbtc_resources nlbtc_grammar nlbtc_schema nlbtc_sema nlbtc_codegen nlbtc_dataset nlbtc_gen
  nlbtc_text nlbtc_nn nlbtc_frontend nlbtc_lf_tokens nlbtc_eval nlbtc_compiler)
# Build-only helpers the stage libraries link privately: a static library's
# private links are part of its exported link interface, so they are exported
# too (they carry nothing into a consumer: their flags are BUILD_INTERFACE).
set(NLBTC_EXPORTED_HELPERS nlbtc_warnings nlbtc_nn_arch)
include(cmake/nlbtcPackage.cmake)

if(NLBTC_BUILD_TESTS)
  enable_testing()
  # The shipped seed data are the published bytes (tests/dataset checks the same by CRC).
  add_test(NAME SeedData.Sha256SumsMatch COMMAND sha256sum --check --strict data/seed/SHA256SUMS
           WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(NLBTC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

