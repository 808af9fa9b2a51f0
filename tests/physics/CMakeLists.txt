symgrasp_test(test_physics SOURCES test_physics.cpp LIBS symgrasp::physics)
