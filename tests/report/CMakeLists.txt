symgrasp_test(test_report SOURCES test_report.cpp LIBS symgrasp::report opencv_core opencv_imgcodecs)
