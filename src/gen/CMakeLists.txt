# Training-data generator (issue 5): seed clauses x phrase templates.
add_library(nlbtc_gen templates.cpp clauses.cpp generator.cpp sexpr.cpp)
target_include_directories(nlbtc_gen PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_gen PUBLIC nlbtc_dataset nlbtc_diagnostics PRIVATE nlbtc_lf_tokens nlbtc_warnings)
