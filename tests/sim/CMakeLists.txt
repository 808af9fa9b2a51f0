symgrasp_test(test_sim SOURCES test_sensor.cpp LIBS symgrasp::sim TBB::tbb)
