// The two Canny backends on rendered frames: OpenCV's OpenCL path (PoCL in CI, a GPU
// elsewhere) must find the CPU path's edges.

#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>

#include "omnipitch/localizer/edge_detector.hpp"
#include "omnipitch/sim/omni_renderer.hpp"
#include "test_paths.hpp"

using namespace omnipitch;

TEST_CASE("CPU and OpenCL Canny agree on rendered frames") {
  // OpenCV's own accuracy test lets the OpenCL path differ slightly from the CPU one.
  constexpr double kMinAgreement = 0.99;  // shared edge pixels over the pixels either marks
  const Scene scene = loadScene(test::sourcePath("scenes/standard.json"));
  OmniRenderer renderer(scene);
  CannyOptions cpu_options, ocl_options;
  ocl_options.backend = CannyBackend::kOpenCl;
  const EdgeDetector cpu(cpu_options, cv::Mat()), ocl(ocl_options, cv::Mat());
  for (const int frame : {0, 400, 800}) {
    const RenderedFrame f =
        renderer.render(scene.trajectory.at(static_cast<std::size_t>(frame)), frame);
    const EdgeImage a = cpu.detect(f.image), b = ocl.detect(f.image);
    const int both = cv::countNonZero(a.edges & b.edges);
    const int either = cv::countNonZero(a.edges | b.edges);
    const double agreement = double(both) / either;
    std::printf("frame %d: %d edge pixels, %.4f %% agreement, OpenCL backend ran on: %s\n", frame,
                either, 100 * agreement, b.device.c_str());
    CHECK(either > 5000);
    CHECK(agreement >= kMinAgreement);
    // Where CI installs an OpenCL runtime it must really run, not fall back.
    if (std::getenv("OMNIPITCH_REQUIRE_OPENCL") != nullptr) CHECK(b.device.rfind("opencl", 0) == 0);
  }
}
