# Training-data generator (issue 5): seed clauses x phrase templates.
add_library(nlbtc_gen templates.cpp clauses.cpp generator.cpp sexpr.cpp)
target_include_directories(nlbtc_gen PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_gen PUBLIC nlbtc_dataset nlbtc_diagnostics PRIVATE nlbtc_lf_tokens nlbtc_warnings)

# `nlbtc gen`, linked into the nlbtc executable by src/cli/CMakeLists.txt.
add_library(nlbtc_cli_gen ${PROJECT_SOURCE_DIR}/src/cli/gen_command.cpp)
target_include_directories(nlbtc_cli_gen PUBLIC ${PROJECT_SOURCE_DIR}/src/cli)
# nlbtc_text (defined after this folder) gives --normalize the text stage's own word normalisation.
target_link_libraries(nlbtc_cli_gen PUBLIC nlbtc_gen nlbtc_dataset nlbtc_io nlbtc_diagnostics CLI11::CLI11
                      PRIVATE nlbtc_text nlbtc_warnings)

# A stand-alone driver, so the corpora can be regenerated before the main CLI links gen.
add_executable(nlbtc_gen_tool ${CMAKE_CURRENT_SOURCE_DIR}/gen_main.cpp)
target_link_libraries(nlbtc_gen_tool PRIVATE nlbtc_cli_gen nlbtc_warnings)
set_target_properties(nlbtc_gen_tool PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
