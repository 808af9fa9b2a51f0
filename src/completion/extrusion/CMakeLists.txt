# completion/extrusion: object completion from extrusions (paper §III-B).
# Rotational extrusion and the dynamic hill climbing minimizer (Yuret & de la Maza 1993); own
# RANSAC line fit on the project's RandomStream, so no PCL here.
symgrasp_module(extrusion
  SOURCES hill_climbing.cpp rotational.cpp linear.cpp choice.cpp
  PUBLIC symgrasp::core
  PRIVATE opencv_core opencv_imgproc)
