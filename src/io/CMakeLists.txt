symgrasp_module(io
  SOURCES mesh_import.cpp mesh_check.cpp mesh_export.cpp config.cpp dataset.cpp procedural.cpp cloud_io.cpp images.cpp
  PUBLIC symgrasp::core
  PRIVATE assimp::assimp yaml-cpp fmt::fmt spdlog::spdlog opencv_core opencv_imgproc opencv_imgcodecs)
target_compile_definitions(symgrasp_io PRIVATE SYMGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
