nlbtc_add_bench(frontend_bench SOURCES frontend_bench.cpp
  LIBS nlbtc_frontend nlbtc_nn nlbtc_schema nlbtc_codegen nlbtc_dataset nlbtc_io)
