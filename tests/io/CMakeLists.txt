symgrasp_test(test_io SOURCES test_mesh_import.cpp test_config.cpp test_datasets.cpp test_clouds.cpp LIBS symgrasp::io)
