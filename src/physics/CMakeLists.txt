# physics: grasps executed on MuJoCo (private to physics.cpp).
symgrasp_module(physics
  SOURCES physics.cpp
  PUBLIC symgrasp::core symgrasp::grasp
  PRIVATE mujoco::mujoco fmt::fmt)
