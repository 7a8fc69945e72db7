nlbtc_add_test(io_test SOURCES io_test.cpp LIBS nlbtc_io)
