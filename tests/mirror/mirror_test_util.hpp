#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "omnipitch/mirror/omni_camera.hpp"
#include "test_paths.hpp"

namespace omnipitch::test {

inline MirrorSpec defaultMirror() {
  return loadMirrorSpec(sourcePath("scenes/mirrors/default.json"));
}

/// Pixels on rings from the image center out to the rim (both included), 24 azimuths
/// each, plus the center itself.
inline std::vector<Eigen::Vector2d> ringPixels(const OmniCamera& camera) {
  std::vector<Eigen::Vector2d> out{camera.center()};
  const double rim = camera.rimRadiusPx();
  for (const double r :
       {1e-9, 0.5, 1.0, 10.0, 50.0, 100.0, 200.0, 300.0, rim - 1.0, rim - 1e-6, rim}) {
    for (int k = 0; k < 24; ++k) {
      const double phi = 2.0 * M_PI * k / 24;
      out.push_back(camera.center() + r * Eigen::Vector2d(std::cos(phi), std::sin(phi)));
    }
  }
  return out;
}

}  // namespace omnipitch::test
