// OSMesa (Mesa 22.3, llvmpipe): an offscreen context renders into our own buffer. Linked with
// PkgConfig::OSMESA only: with the system libGL/libOpenGL linked before libOSMesa the GL calls go
// to the wrong library and the image stays black with no error (docs/BUILDING.md, pitfall 4).
// GL/gl.h comes from libgl-dev, a dependency of libosmesa6-dev.
#include <GL/osmesa.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace {

TEST(OsMesa, ClearsOffscreenBufferToRed) {
  constexpr int kWidth = 64, kHeight = 48;
  OSMesaContext context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  ASSERT_NE(context, nullptr);
  std::vector<std::uint8_t> buffer(std::size_t(kWidth) * kHeight * 4, 0x55);
  ASSERT_TRUE(OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, kWidth, kHeight));

  const GLubyte* version = glGetString(GL_VERSION);
  ASSERT_NE(version, nullptr) << "GL calls do not reach OSMesa (docs/BUILDING.md, pitfall 4)";
  const GLubyte* renderer = glGetString(GL_RENDERER);
  ASSERT_NE(renderer, nullptr);
  std::cout << "[ osmesa   ] GL_VERSION " << reinterpret_cast<const char*>(version)
            << ", GL_RENDERER " << reinterpret_cast<const char*>(renderer) << "\n";

  glViewport(0, 0, kWidth, kHeight);
  glClearColor(1.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glFinish();
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));

  std::vector<std::uint8_t> read(buffer.size(), 0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, kWidth, kHeight, GL_RGBA, GL_UNSIGNED_BYTE, read.data());
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));

  std::size_t wrong_buffer = 0, wrong_read = 0;
  for (std::size_t i = 0; i < buffer.size(); i += 4) {
    const std::uint8_t red[4] = {255, 0, 0, 255};
    wrong_buffer += std::memcmp(&buffer[i], red, 4) != 0;
    wrong_read += std::memcmp(&read[i], red, 4) != 0;
  }
  EXPECT_EQ(wrong_buffer, 0u) << "pixels of the OSMesa buffer that are not (255,0,0,255)";
  EXPECT_EQ(wrong_read, 0u) << "pixels from glReadPixels that are not (255,0,0,255)";

  OSMesaDestroyContext(context);
}

}  // namespace
