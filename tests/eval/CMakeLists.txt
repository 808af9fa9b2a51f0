symgrasp_test(test_eval SOURCES test_surface_metrics.cpp LIBS symgrasp::eval)
