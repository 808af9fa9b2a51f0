# arm: LWA3 kinematics. Construction and limits (lwa3.cpp), forward kinematics (forward.cpp), the
# Jacobian and manipulability (jacobian.cpp), the arm angle (arm_angle.cpp), closed-form inverse
# kinematics (inverse.cpp) and feasible arm-angle intervals (feasible_arm_angles.cpp).
symgrasp_module(arm
  SOURCES lwa3.cpp forward.cpp jacobian.cpp arm_angle.cpp inverse.cpp feasible_arm_angles.cpp
  PUBLIC symgrasp::core)
