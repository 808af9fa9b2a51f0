# report: the renderer's known-answer tests (test_report.cpp), charts (test_charts.cpp), the page
# and its figure files (test_html.cpp), and the page in headless Chromium through check_page.py
# (test_page_check.cpp; skipped without chromium or python3).
symgrasp_test(test_report
  SOURCES test_report.cpp test_charts.cpp test_html.cpp test_page_check.cpp
  LIBS symgrasp::report opencv_core opencv_imgproc opencv_imgcodecs)
