symgrasp_module(io
  SOURCES mesh_import.cpp mesh_check.cpp ply_format.cpp mesh_export.cpp config.cpp dataset.cpp procedural.cpp cloud_io.cpp images.cpp
          isolated_import.cpp scene_check.cpp
  PUBLIC symgrasp::core
  PRIVATE assimp::assimp yaml-cpp fmt::fmt spdlog::spdlog opencv_core opencv_imgproc opencv_imgcodecs
          nlohmann_json::nlohmann_json pugixml::pugixml)
target_compile_definitions(symgrasp_io PRIVATE SYMGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SYMGRASP_IMPORTER_BUILD_PATH="${CMAKE_BINARY_DIR}/bin/symgrasp-import")

# The helper process that runs assimp on formats without our pre-check (isolated_import.cpp):
# every executable that loads meshes depends on it (add_dependencies in app/ and tests/).
# (Not in the libFuzzer build: its targets only reach the pre-checked formats, in process.)
if(NOT SYMGRASP_FUZZ)
  add_executable(symgrasp-import import_helper.cpp)
  target_link_libraries(symgrasp-import PRIVATE symgrasp::io)
  set_target_properties(symgrasp-import PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
endif()
