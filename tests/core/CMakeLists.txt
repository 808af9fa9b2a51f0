symgrasp_test(test_core SOURCES test_rng.cpp test_shapes.cpp test_conventions.cpp LIBS symgrasp::core)
