#include "vsrrt/sim/gl_context.h"

#include <cstdlib>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

TEST(GlContextTest, ParsesBackendNames) {
  GlBackend backend = GlBackend::kOsmesa;
  EXPECT_FALSE(ParseGlBackendRequest("", &backend));
  EXPECT_FALSE(ParseGlBackendRequest("auto", &backend));
  EXPECT_TRUE(ParseGlBackendRequest("egl", &backend));
  EXPECT_EQ(backend, GlBackend::kEgl);
  EXPECT_TRUE(ParseGlBackendRequest("osmesa", &backend));
  EXPECT_EQ(backend, GlBackend::kOsmesa);
  EXPECT_EQ(to_string(GlBackend::kEgl), "egl");
}

TEST(GlContextTest, UnknownBackendGivesAClearError) {
  try {
    GlContext::Acquire("vulkan");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'vulkan'"), std::string::npos) << message;
    EXPECT_NE(message.find("egl, osmesa, auto"), std::string::npos) << message;
    EXPECT_NE(message.find("VSRRT_GL"), std::string::npos) << message;
  }
  // The same through the environment variable.
  ::setenv("VSRRT_GL", "bogus", 1);
  EXPECT_THROW(GlContext::Acquire(""), Error);
  ::unsetenv("VSRRT_GL");
}

TEST(GlContextTest, CreatesAContextAndRejectsASecondBackend) {
  GlContext& context = GlContext::Acquire("auto");
  EXPECT_FALSE(context.description().empty());
  EXPECT_EQ(&GlContext::Acquire(to_string(context.backend())), &context);
  const std::string other = context.backend() == GlBackend::kEgl ? "osmesa" : "egl";
  EXPECT_THROW(GlContext::Acquire(other), Error);
  context.MakeCurrent();
}

}  // namespace
}  // namespace vsrrt
