symgrasp_test(test_io SOURCES test_mesh_import.cpp test_config.cpp test_datasets.cpp test_clouds.cpp test_isolation.cpp
              LIBS symgrasp::io)
if(TARGET symgrasp-import)
  add_dependencies(test_io symgrasp-import)
endif()
