symgrasp_test(test_results SOURCES test_results.cpp LIBS symgrasp::results)
