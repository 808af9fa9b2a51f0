symgrasp_test(test_pipeline SOURCES test_pipeline.cpp LIBS symgrasp::pipeline symgrasp::sim)
