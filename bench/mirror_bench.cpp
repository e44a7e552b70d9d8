// Throughput of the camera model: points per second for each direction and each path.
//   build/bench/mirror_bench   (or build/bin/mirror_bench)

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "omnipitch/mirror/omni_camera.hpp"
#include "omnipitch/mirror/radial_calibration.hpp"

namespace {

using omnipitch::OmniCamera;

const OmniCamera& camera(bool tilted) {
  static const OmniCamera ideal(
      omnipitch::loadMirrorSpec(OMNIPITCH_SOURCE_DIR "/scenes/mirrors/default.json"));
  static const OmniCamera misaligned([] {
    omnipitch::MirrorSpec s =
        omnipitch::loadMirrorSpec(OMNIPITCH_SOURCE_DIR "/scenes/mirrors/default.json");
    s.mounting.tilt_rad = 0.01;
    s.mounting.camera_offset_m = {0.001, 0.0, 0.0};
    return s;
  }());
  return tilted ? misaligned : ideal;
}

std::vector<Eigen::Vector2d> floorPoints() {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> dist(0.2, 10.0), phi(-M_PI, M_PI);
  std::vector<Eigen::Vector2d> out(4096);
  for (auto& p : out) {
    const double d = dist(rng), a = phi(rng);
    p = {d * std::cos(a), d * std::sin(a)};
  }
  return out;
}

std::vector<Eigen::Vector2d> pixels(const OmniCamera& cam) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : floorPoints()) out.push_back(*cam.floorToPixel(p));
  return out;
}

template <typename F>
void runOver(benchmark::State& state, const std::vector<Eigen::Vector2d>& in, F f) {
  for (auto _ : state) {
    for (const auto& x : in) benchmark::DoNotOptimize(f(x));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * in.size()));
}

void BM_FloorToPixelIdeal(benchmark::State& state) {
  runOver(state, floorPoints(),
          [](const Eigen::Vector2d& p) { return camera(false).floorToPixel(p); });
}
void BM_PixelToFloorIdeal(benchmark::State& state) {
  runOver(state, pixels(camera(false)),
          [](const Eigen::Vector2d& q) { return camera(false).pixelToFloor(q); });
}
void BM_BackProjectExact(benchmark::State& state) {
  runOver(state, pixels(camera(false)),
          [](const Eigen::Vector2d& q) { return camera(false).backProjectExact(q); });
}
void BM_FloorToPixelExactTilted(benchmark::State& state) {
  runOver(state, floorPoints(),
          [](const Eigen::Vector2d& p) { return camera(true).floorToPixel(p); });
}
void BM_PixelToFloorExactTilted(benchmark::State& state) {
  runOver(state, pixels(camera(true)),
          [](const Eigen::Vector2d& q) { return camera(true).pixelToFloor(q); });
}
void BM_CalibrationPixelToFloor(benchmark::State& state) {
  static const omnipitch::RadialCalibration calib =
      omnipitch::calibrateCamera(camera(false)).calibration;
  runOver(state, pixels(camera(false)),
          [](const Eigen::Vector2d& q) { return calib.pixelToFloor(q); });
}

BENCHMARK(BM_FloorToPixelIdeal);
BENCHMARK(BM_PixelToFloorIdeal);
BENCHMARK(BM_BackProjectExact);
BENCHMARK(BM_FloorToPixelExactTilted);
BENCHMARK(BM_PixelToFloorExactTilted);
BENCHMARK(BM_CalibrationPixelToFloor);

}  // namespace

BENCHMARK_MAIN();
