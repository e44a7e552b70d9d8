omnipitch_test(field SOURCES pose2_test.cpp field_spec_test.cpp field_model_test.cpp nearest_line_grid_test.cpp DEPS omnipitch::field)
