nlbtc_add_test(dataset_test SOURCES dataset_test.cpp LIBS nlbtc_dataset ZLIB::ZLIB)
