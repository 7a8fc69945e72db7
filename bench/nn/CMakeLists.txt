nlbtc_add_bench(nn_bench SOURCES nn_bench.cpp LIBS nlbtc_nn nlbtc_dataset nlbtc_io)
