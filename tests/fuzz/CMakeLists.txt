# libFuzzer targets; see README.md here for the commands.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(WARNING "NLBTC_BUILD_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++): fuzz targets skipped")
  return()
endif()

# The libraries a target reads its input through get coverage instrumentation
# (fuzzer-no-link) and the same sanitizers, so findings inside them are seen.
foreach(library nlbtc_text nlbtc_speech)
  target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
endforeach()

function(nlbtc_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${ARGN} nlbtc_warnings)
endfunction()

nlbtc_fuzz_target(fuzz_lf_parser nlbtc_grammar)
nlbtc_fuzz_target(fuzz_text_stage nlbtc_text)
nlbtc_fuzz_target(fuzz_wav nlbtc_speech)
# The grammar's own source is compiled into the target, so it alone is instrumented; the rest of nlbtc_nn
# (Eigen-heavy, and not what this target reads input through) stays as it is. The archive's copy of
# output_grammar.o is then never pulled in.
nlbtc_fuzz_target(fuzz_output_grammar nlbtc_nn)
target_sources(fuzz_output_grammar PRIVATE ${PROJECT_SOURCE_DIR}/src/nn/output_grammar.cpp)
