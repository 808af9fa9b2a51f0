symgrasp_test(test_arm SOURCES test_arm.cpp LIBS symgrasp::arm)
