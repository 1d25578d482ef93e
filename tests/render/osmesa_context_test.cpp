// The headless OpenGL context: created and current on construction, a software
// renderer behind it, and MakeCurrent switching between two contexts and threads.

#include "pneumarm/render/osmesa_context.hpp"

#include <GL/osmesa.h>
#include <gtest/gtest.h>

#include <string>
#include <thread>

namespace pneumarm::render {
namespace {

TEST(OsmesaContext, IsCurrentOnceMadeAndRendersInSoftware) {
  OsmesaContext context;
  ASSERT_NE(OSMesaGetCurrentContext(), nullptr);
  const std::string renderer = context.Renderer();
  EXPECT_FALSE(renderer.empty());
  // Mesa's software rasterisers: llvmpipe, or softpipe without LLVM
  EXPECT_TRUE(renderer.find("llvmpipe") != std::string::npos ||
              renderer.find("softpipe") != std::string::npos)
      << renderer;
}

TEST(OsmesaContext, MakeCurrentSwitchesBetweenContexts) {
  OsmesaContext first;
  const OSMesaContext first_handle = OSMesaGetCurrentContext();
  OsmesaContext second;  // current now
  const OSMesaContext second_handle = OSMesaGetCurrentContext();
  EXPECT_NE(first_handle, second_handle);
  first.MakeCurrent();
  EXPECT_EQ(OSMesaGetCurrentContext(), first_handle);
  // Renderer() makes its own context current
  const std::string renderer = second.Renderer();
  EXPECT_EQ(OSMesaGetCurrentContext(), second_handle);
  EXPECT_EQ(first.Renderer(), renderer);
  EXPECT_EQ(OSMesaGetCurrentContext(), first_handle);
}

TEST(OsmesaContext, EachThreadHasItsOwnCurrentContext) {
  OsmesaContext here;
  const OSMesaContext here_handle = OSMesaGetCurrentContext();
  std::string there_renderer;
  std::thread t([&] {
    EXPECT_EQ(OSMesaGetCurrentContext(), nullptr);  // a new thread starts with none
    OsmesaContext there;
    EXPECT_NE(OSMesaGetCurrentContext(), here_handle);
    there_renderer = there.Renderer();
  });
  t.join();
  EXPECT_EQ(OSMesaGetCurrentContext(), here_handle);
  EXPECT_EQ(there_renderer, here.Renderer());
}

}  // namespace
}  // namespace pneumarm::render
