omnipitch_test(report SOURCES table_test.cpp DEPS omnipitch::report)
