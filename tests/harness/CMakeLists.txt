omnipitch_test(harness SOURCES cli_test.cpp DEPS omnipitch::harness)
