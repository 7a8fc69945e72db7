# End-to-end scoring of commands against the trees they mean (`nlbtc score`,
# eval.cpp), dataset lint (`nlbtc check`, lint.cpp), and a model's exact match on
# a corpus plus the dev split (`nlbtc eval`, `nlbtc train`, exact_match.cpp).
# The compiler under test is passed in, so this stage needs no model.
add_library(nlbtc_eval eval.cpp lint.cpp exact_match.cpp)
target_include_directories(nlbtc_eval PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_eval
  PUBLIC nlbtc_schema nlbtc_dataset nlbtc_diagnostics
  PRIVATE nlbtc_grammar nlbtc_sema nlbtc_codegen tinyxml2::tinyxml2 nlbtc_warnings)
