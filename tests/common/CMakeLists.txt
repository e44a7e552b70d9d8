omnipitch_test(common SOURCES json_reader_test.cpp file_io_test.cpp statistics_test.cpp csv_test.cpp
                        random_test.cpp DEPS omnipitch::common)
