# report: offscreen figures. OpenGL 3.3 core through OSMesa (llvmpipe), never OpenGL::GL, GLEW or
# VTK (docs/BUILDING.md, pitfall 4: a system libGL ahead of libOSMesa renders black); OpenCV by named
# modules only (pitfall 10). The context and GL entry points (gl_context.cpp), GLSL (shaders.cpp),
# cameras (camera.cpp), the renderer's lifecycle (renderer.cpp) and draw calls (drawing.cpp),
# PNG/panel/thumbnail images (images.cpp), bar charts and box plots drawn with OpenCV (charts.cpp),
# figure files with thumbnails (figures.cpp) and the run's offline HTML page (html.cpp).
symgrasp_module(report
  SOURCES gl_context.cpp shaders.cpp camera.cpp renderer.cpp drawing.cpp images.cpp charts.cpp
          figures.cpp html.cpp
  PUBLIC symgrasp::core
  PRIVATE PkgConfig::OSMESA opencv_core opencv_imgproc opencv_imgcodecs)
