symgrasp_module(results
  SOURCES json.cpp metrics.cpp tables.cpp summary.cpp results_file.cpp baseline.cpp
  PUBLIC symgrasp::core
  PRIVATE yaml-cpp fmt::fmt nlohmann_json::nlohmann_json)
