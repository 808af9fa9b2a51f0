# Left out of the sanitizer build unless SYMGRASP_SANITIZE_POISSON (src/completion/surface).
if(NOT SYMGRASP_SANITIZE OR SYMGRASP_SANITIZE_POISSON)
  symgrasp_test(test_surface SOURCES test_surface.cpp
    LIBS symgrasp::surface symgrasp::eval)
endif()
