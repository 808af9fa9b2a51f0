symgrasp_test(test_sim SOURCES test_sensor.cpp LIBS symgrasp::sim TBB::tbb)
symgrasp_test(test_sim_cut SOURCES test_cut.cpp LIBS symgrasp::sim symgrasp::eval)
