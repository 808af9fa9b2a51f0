symgrasp_test(test_perception SOURCES test_perception.cpp LIBS symgrasp::perception)
