# End-to-end scoring of commands against the trees they mean (`nlbtc score`).
# The compiler under test is passed in, so this stage needs no model.
add_library(nlbtc_eval eval.cpp)
target_include_directories(nlbtc_eval PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_eval
  PUBLIC nlbtc_schema nlbtc_diagnostics
  PRIVATE nlbtc_grammar nlbtc_sema nlbtc_codegen nlbtc_dataset tinyxml2::tinyxml2 nlbtc_warnings)
