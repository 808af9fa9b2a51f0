# physics: grasps executed on MuJoCo (private to physics.cpp).
symgrasp_module(physics
  SOURCES physics.cpp decompose.cpp
  PUBLIC symgrasp::core symgrasp::grasp symgrasp::io
  PRIVATE symgrasp::eval mujoco::mujoco fmt::fmt)
