nlbtc_add_test(compiler_test SOURCES compiler_test.cpp LIBS nlbtc_compiler Threads::Threads)
