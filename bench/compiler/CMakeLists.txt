nlbtc_add_bench(compile_bench SOURCES compile_bench.cpp
  LIBS nlbtc_grammar nlbtc_sema nlbtc_schema nlbtc_codegen nlbtc_dataset nlbtc_io)
