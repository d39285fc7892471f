// The GL layer: RAII wrappers, readback orientation, error checks, shaders.
#include <gtest/gtest.h>
#include <pbpr/error.h>
#include <pbpr/gl_objects.h>
#include <pbpr/renderer.h>

#include <type_traits>

#include "gl/check.h"
#include "gl/objects.h"
#include "gl/program.h"
#include "gl_fixture.h"
#include "stray_cloud.h"

using namespace pbpr;

static_assert(!std::is_copy_constructible_v<gl::Buffer>);
static_assert(!std::is_copy_assignable_v<gl::Texture2D>);
static_assert(std::is_nothrow_move_constructible_v<gl::VertexArray>);
static_assert(std::is_nothrow_move_assignable_v<gl::Handle<gl::TextureTraits>>);

class GlCore : public ::testing::Test {
 protected:
  void SetUp() override { test::glContext(); }
};

TEST_F(GlCore, HandlesMoveAndDelete) {
  gl::Handle<gl::TextureTraits> a;
  const GLuint id = a.id();
  ASSERT_NE(id, 0u);
  glBindTexture(GL_TEXTURE_2D, id);  // a name becomes a texture once bound
  EXPECT_EQ(glIsTexture(id), GL_TRUE);
  gl::Handle<gl::TextureTraits> b = std::move(a);
  EXPECT_EQ(a.id(), 0u);  // NOLINT(bugprone-use-after-move): the moved-from state is the point
  EXPECT_EQ(b.id(), id);
  { gl::Handle<gl::TextureTraits> c = std::move(b); }
  glBindTexture(GL_TEXTURE_2D, 0);
  EXPECT_EQ(glIsTexture(id), GL_FALSE) << "the destructor deletes the texture";
}

TEST_F(GlCore, NoCreateTouchesNoContextAndReleaseKeepsTheObject) {
  gl::VertexArray empty{gl::NoCreate};
  EXPECT_FALSE(empty);
  gl::VertexArray vao;
  const GLuint id = vao.release();
  EXPECT_EQ(vao.id(), 0u);
  gl::VertexArray adopted = gl::VertexArray::wrap(id);
  EXPECT_EQ(adopted.id(), id);
}

TEST_F(GlCore, ReadbackIsTopRowFirstAndBgra) {
  // An asymmetric image: red in the top-left quadrant, green in the
  // bottom-right, black elsewhere, drawn with GL's bottom-up coordinates.
  const int w = 64, h = 32;
  gl::Framebuffer fb(w, h, {GL_RGBA8}, false);
  fb.bind();
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, h / 2, w / 2, h / 2);  // GL y grows upward: this is the top-left
  glClearColor(1, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glScissor(w / 2, 0, w / 2, h / 2);  // bottom-right
  glClearColor(0, 1, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  PBPR_GL_CHECK("drawing the orientation pattern");

  const cv::Mat img = fb.readColor8();
  ASSERT_EQ(img.cols, w);
  ASSERT_EQ(img.rows, h);
  ASSERT_EQ(img.type(), CV_8UC4);
  EXPECT_EQ(img.at<cv::Vec4b>(0, 0), cv::Vec4b(0, 0, 255, 255));          // top-left red (BGRA)
  EXPECT_EQ(img.at<cv::Vec4b>(h - 1, w - 1), cv::Vec4b(0, 255, 0, 255));  // bottom-right green
  EXPECT_EQ(img.at<cv::Vec4b>(h - 1, 0), cv::Vec4b(0, 0, 0, 255));        // bottom-left black
  EXPECT_EQ(img.at<cv::Vec4b>(0, w - 1), cv::Vec4b(0, 0, 0, 255));        // top-right black

  const cv::Mat f = fb.readColor32F();
  ASSERT_EQ(f.type(), CV_32FC4);
  EXPECT_EQ(f.at<cv::Vec4f>(0, 0), cv::Vec4f(1, 0, 0, 1));  // float readback is RGBA
}

TEST_F(GlCore, ErrorChecksThrowWithTheCallSite) {
  ASSERT_TRUE(glErrorChecks()) << "the GL tests run with checks on";
  glEnable(0x1234);  // not a capability: GL_INVALID_ENUM
  try {
    PBPR_GL_CHECK("enabling a bogus capability");
    FAIL() << "no GlError";
  } catch (const GlError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("GL_INVALID_ENUM"), std::string::npos) << m;
    EXPECT_NE(m.find("enabling a bogus capability"), std::string::npos) << m;
    EXPECT_NE(m.find("test_gl_core.cpp"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(PBPR_GL_CHECK("after the error was drained"));
}

TEST_F(GlCore, ShaderSourceGetsOneVersionLineAndDefines) {
  gl::ShaderSource src{GL_FRAGMENT_SHADER, "points.frag", {{"PBPR_FEATURE", "1"}}, 330};
  const std::string text = src.assemble();
  EXPECT_EQ(text.rfind("#version 330 core\n#define PBPR_FEATURE 1\n", 0), 0u) << text;
  EXPECT_EQ(text.find("#version", 1), std::string::npos) << "shader files carry no #version";
  EXPECT_THROW(gl::embeddedShader("no-such.vert"), GlError);
}

TEST_F(GlCore, IncompleteFramebufferIsAnError) {
  // Depth formats are not colour-renderable.
  EXPECT_THROW(gl::Framebuffer(4, 4, {GL_DEPTH_COMPONENT24}, false), Error);
  while (glGetError() != GL_NO_ERROR) {
  }
}

TEST_F(GlCore, LiveObjectCountsFollowTheWrappers) {
  // pbpr-bench --soak's leak check: each wrapper counts its object while it
  // owns it (created, moved, adopted by wrap(), given up by release()).
  const GlObjectCounts before = liveGlObjects();
  {
    gl::Handle<gl::TextureTraits> t;
    gl::Buffer b;
    EXPECT_EQ(liveGlObjects().textures, before.textures + 1);
    EXPECT_EQ(liveGlObjects().buffers, before.buffers + 1);
    gl::Handle<gl::TextureTraits> moved = std::move(t);
    EXPECT_EQ(liveGlObjects().textures, before.textures + 1) << "a move counts nothing";
    const GLuint id = moved.release();
    EXPECT_EQ(liveGlObjects().textures, before.textures);
    auto adopted = gl::Handle<gl::TextureTraits>::wrap(id);
    EXPECT_EQ(liveGlObjects().textures, before.textures + 1);
  }
  EXPECT_EQ(liveGlObjects().total(), before.total());

  // A renderer's frames make passes and targets; the second frame of the
  // same size makes no more, and the renderer gives them all back.
  {
    Renderer renderer(test::glContext());
    renderer.setPointCloud(test::sphereWithStrays({}, false));
    EibprSettings s;
    s.width = s.height = 64;
    const Camera camera = renderer.defaultCamera(1.0f);
    renderer.renderPainterly(camera, s, PainterlySettings{});
    const GlObjectCounts first = liveGlObjects();
    EXPECT_GT(first.textures, before.textures);
    EXPECT_GT(first.programs, before.programs);
    renderer.renderPainterly(camera, s, PainterlySettings{});
    EXPECT_EQ(liveGlObjects().total(), first.total());
  }
  EXPECT_EQ(liveGlObjects().total(), before.total()) << "the renderer leaked GL objects";
}
