# The LF front end: Flex scanner + Bison parser (grammar/lf.{l,y}) -> typed AST.
BISON_TARGET(lf_parser ${PROJECT_SOURCE_DIR}/grammar/lf.y ${CMAKE_CURRENT_BINARY_DIR}/lf_parser.cpp
             DEFINES_FILE ${CMAKE_CURRENT_BINARY_DIR}/lf_parser.hpp
             COMPILE_FLAGS "-Wall -Werror")
FLEX_TARGET(lf_scanner ${PROJECT_SOURCE_DIR}/grammar/lf.l ${CMAKE_CURRENT_BINARY_DIR}/lf_scanner.cpp
            DEFINES_FILE ${CMAKE_CURRENT_BINARY_DIR}/lf_scanner.hpp)
ADD_FLEX_BISON_DEPENDENCY(lf_scanner lf_parser)

# The LF's token spellings (include/nlbtc/lf_tokens.hpp), on their own so the
# text stage and the generator can share them without the parser.
add_library(nlbtc_lf_tokens lf_tokens.cpp control_nodes.cpp)
target_include_directories(nlbtc_lf_tokens PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_lf_tokens PRIVATE nlbtc_warnings)

add_library(nlbtc_grammar
  ast.cpp
  driver.cpp
  incremental.cpp
  prefix.cpp
  scanner.cpp
  token_tables.cpp
  ${BISON_lf_parser_OUTPUTS}
  ${FLEX_lf_scanner_OUTPUTS})
target_include_directories(nlbtc_grammar
  PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(nlbtc_grammar PUBLIC nlbtc_lf_tokens nlbtc_diagnostics PRIVATE nlbtc_warnings)

# Generated code is not ours to keep warning-free; everything else is.
set_source_files_properties(${BISON_lf_parser_OUTPUTS} ${FLEX_lf_scanner_OUTPUTS}
  PROPERTIES COMPILE_OPTIONS "-Wno-error;-Wno-unused-parameter;-Wno-sign-compare;-Wno-unused-function")

# libFuzzer needs coverage instrumentation in the code under test (tests/fuzz).
if(NLBTC_BUILD_FUZZ AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  target_compile_options(nlbtc_grammar PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  target_compile_options(nlbtc_lf_tokens PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  # Whatever links the instrumented library needs the sanitizer runtimes.
  target_link_options(nlbtc_grammar INTERFACE -fsanitize=address,undefined)
endif()
