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
option(NLBTC_BUILD_TESTS "Build the GoogleTest suites" ON)
option(NLBTC_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(NLBTC_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)

# Every dependency is a Debian package; nothing is downloaded at build time.
find_package(BISON 3.8 REQUIRED)
find_package(FLEX 2.6 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tinyxml2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)

if(NLBTC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings are errors on our own code only (generated parser code is included
# through targets that use nlbtc_generated_warnings instead).
add_library(nlbtc_warnings INTERFACE)
target_compile_options(nlbtc_warnings INTERFACE -Wall -Wextra -Werror)
# GCC 12 at -O2/-O3 reports -Wrestrict on plain std::string concatenation
# inside libstdc++ (GCC bug 105329, fixed in 13); it is not about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(nlbtc_warnings INTERFACE -Wno-restrict)
endif()
# Sanitizer instrumentation defeats GCC's flow analysis: -Wmaybe-uninitialized
# then fires inside libstdc++ (std::regex, std::function) in code that builds
# cleanly without it. The sanitizers themselves check what the warning guesses.
if(NLBTC_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(nlbtc_warnings INTERFACE -Wno-maybe-uninitialized)
endif()

# Where the CLI looks for model/ and data/ when run from the build tree.
set(NLBTC_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

add_subdirectory(src)

if(NLBTC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(NLBTC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

install(TARGETS nlbtc RUNTIME DESTINATION bin)
install(FILES data/schema/robot.xml DESTINATION share/nlbtc/schema)
install(FILES model/robot.nlbtc DESTINATION share/nlbtc/model OPTIONAL)
