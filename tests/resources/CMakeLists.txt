nlbtc_add_test(resources_test SOURCES resources_test.cpp LIBS nlbtc_resources nlbtc_io)
add_dependencies(resources_test nlbtc)
