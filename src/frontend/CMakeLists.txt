add_library(nlbtc_frontend frontend.cpp constraint.cpp control_words.cpp)
target_include_directories(nlbtc_frontend PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_frontend
  PUBLIC nlbtc_nn nlbtc_schema nlbtc_diagnostics
  PRIVATE nlbtc_text nlbtc_grammar nlbtc_sema nlbtc_lf_tokens nlbtc_warnings)
