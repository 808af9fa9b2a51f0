symgrasp_module(grasp
  SOURCES gripper.cpp collision.cpp grasp_check.cpp reach.cpp planner.cpp manipulability_search.cpp execution.cpp
  PUBLIC symgrasp::core symgrasp::arm)
