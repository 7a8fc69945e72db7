# The CLI is thin: it parses flags and wires the stage libraries together.
add_executable(nlbtc main.cpp compile.cpp check.cpp score.cpp resources.cpp utterances.cpp)
target_link_libraries(nlbtc PRIVATE
  nlbtc_eval nlbtc_frontend nlbtc_grammar nlbtc_schema nlbtc_sema nlbtc_codegen nlbtc_dataset nlbtc_io nlbtc_diagnostics
  CLI11::CLI11 nlbtc_warnings)
# Subcommands that live beside their stage (train/eval with nn, gen with gen).
if(TARGET nlbtc_cli_train)
  target_link_libraries(nlbtc PRIVATE nlbtc_cli_train)
  target_compile_definitions(nlbtc PRIVATE NLBTC_HAS_TRAINER=1)
endif()
if(TARGET nlbtc_cli_gen)
  target_link_libraries(nlbtc PRIVATE nlbtc_cli_gen)
  target_compile_definitions(nlbtc PRIVATE NLBTC_HAS_GEN=1)
endif()
target_compile_definitions(nlbtc PRIVATE NLBTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Put the binary at the top of the build tree so README commands stay short.
set_target_properties(nlbtc PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
