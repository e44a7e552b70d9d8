omnipitch_test(scoring SOURCES scoring_test.cpp DEPS omnipitch::scoring)
