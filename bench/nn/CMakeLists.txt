nlbtc_add_bench(nn_bench SOURCES nn_bench.cpp LIBS nlbtc_nn nlbtc_dataset nlbtc_io)
nlbtc_add_bench(kernel_bench SOURCES kernel_bench.cpp LIBS nlbtc_nn_arch)
target_include_directories(kernel_bench PRIVATE ${PROJECT_SOURCE_DIR}/src/nn)
