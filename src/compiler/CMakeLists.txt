# nlbtc_compiler: the public entry point (include/nlbtc/compiler.hpp) that
# loads the model and schema once and runs the stages in order.
add_library(nlbtc_compiler compiler.cpp)
target_include_directories(nlbtc_compiler PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(nlbtc_compiler
  PUBLIC nlbtc_codegen nlbtc_schema nlbtc_diagnostics
  PRIVATE nlbtc_frontend nlbtc_grammar nlbtc_sema nlbtc_nn nlbtc_io nlbtc_resources nlbtc_warnings)
