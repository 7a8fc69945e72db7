# libFuzzer targets; see README.md here for the commands.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(WARNING "NLBTC_BUILD_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++): fuzz targets skipped")
  return()
endif()

add_executable(fuzz_lf_parser fuzz_lf_parser.cpp)
target_compile_options(fuzz_lf_parser PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_lf_parser PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_lf_parser PRIVATE nlbtc_grammar nlbtc_warnings)
