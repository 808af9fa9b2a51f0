symgrasp_test(test_grasp SOURCES test_collision.cpp test_planner.cpp test_execution.cpp LIBS symgrasp::grasp)
