// The two OpenGL backends (OSMesa and surfaceless EGL, both llvmpipe here) against each
// other: the same scene gives the same bytes in either, also with both alive in one process
// and their frames interleaved, and a backend that is not there or not named right fails
// with one clear error.

#include <catch2/catch.hpp>
#include <opencv2/core.hpp>

#include <cstdlib>
#include <string>

#include "omnipitch/sim/gl_context.hpp"
#include "omnipitch/sim/omni_renderer.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

namespace {

// Sets an environment variable for one scope and puts back what was there.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (old_) {
      setenv(name_, old_->c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

}  // namespace

TEST_CASE("OSMesa and EGL render the same bytes, both alive and interleaved in one process",
          "[gl]") {
  const Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
  OmniRenderer osmesa(scene, GlBackend::kOsmesa);
  OmniRenderer egl(scene, GlBackend::kEgl);
  CHECK(osmesa.glBackend() == GlBackend::kOsmesa);
  CHECK(egl.glBackend() == GlBackend::kEgl);
  std::printf("osmesa: %s\negl:    %s\n", osmesa.glDescription().c_str(),
              egl.glDescription().c_str());
  for (const int k : {0, 250, 500}) {
    const Pose2 pose = scene.trajectory.at(static_cast<std::size_t>(k));
    // EGL first on one frame, OSMesa first on the next: each render makes its own context
    // current, whatever the other left.
    const bool egl_first = k % 500 == 0;
    RenderedFrame a, b;
    if (egl_first) {
      b = egl.render(pose, k, true);
      a = osmesa.render(pose, k, true);
    } else {
      a = osmesa.render(pose, k, true);
      b = egl.render(pose, k, true);
    }
    INFO("frame " << k);
    CHECK(same(a.image, b.image));
    CHECK(same(a.line_mask, b.line_mask));
    CHECK(same(a.sample_ids, b.sample_ids));
    CHECK(a.circle_visible == b.circle_visible);
    CHECK(cv::countNonZero(a.line_mask) > 2000);  // a frame with lines, not two blank ones
  }
}

TEST_CASE("the backend comes from the argument, else OMNIPITCH_GL, and a wrong name is refused",
          "[gl]") {
  CHECK(parseGlBackend("osmesa", "--gl") == GlBackend::kOsmesa);
  CHECK(parseGlBackend("egl", "--gl") == GlBackend::kEgl);
  CHECK(parseGlBackend("auto", "--gl") == std::nullopt);
  REQUIRE_THROWS_WITH(parseGlBackend("vulkan", "--gl"),
                      "--gl: 'vulkan' is no OpenGL backend; expected osmesa, egl or auto");
  {
    const ScopedEnv env("OMNIPITCH_GL", "egl");
    CHECK(GlContext().backend() == GlBackend::kEgl);
    CHECK(GlContext(GlBackend::kOsmesa).backend() == GlBackend::kOsmesa);  // the argument wins
  }
  {
    const ScopedEnv env("OMNIPITCH_GL", "osmesa");
    CHECK(GlContext().backend() == GlBackend::kOsmesa);
  }
  {
    const ScopedEnv env("OMNIPITCH_GL", "auto");
    CHECK(GlContext().backend() == GlBackend::kOsmesa);  // OSMesa first when it is there
  }
  {
    const ScopedEnv env("OMNIPITCH_GL", "gles");
    REQUIRE_THROWS_WITH(GlContext(),
                        "OMNIPITCH_GL: 'gles' is no OpenGL backend; expected "
                        "osmesa, egl or auto");
  }
}
