nlbtc_add_test(cli_test SOURCES cli_test.cpp LIBS nlbtc_io)
add_dependencies(cli_test nlbtc)
