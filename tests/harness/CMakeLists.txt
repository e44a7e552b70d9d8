omnipitch_test(harness SOURCES sweep_test.cpp DEPS omnipitch::harness omnipitch::cli)
