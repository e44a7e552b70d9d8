// What a team records and gives `track`, `score` and every frame reader: the first byte
// picks the reader (odometry CSV, heading CSV, an estimates CSV scored against a fixed
// truth, a poses CSV, an image file read as a frame or as a mask), the rest is the file.

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "fuzz_input.hpp"
#include "omnipitch/harness/pose_csv.hpp"
#include "omnipitch/harness/score_estimates.hpp"
#include "omnipitch/harness/track_csv.hpp"
#include "omnipitch/localizer/image_file.hpp"

using namespace omnipitch;

namespace {

// Three frames of truth, as `render` writes it.
const std::string& truthCsv() {
  static const std::string path = [] {
    const std::string p = (fuzz::scratchFolder() / "truth.csv").string();
    std::ofstream(p) << "frame,x_m,y_m,theta_deg,circle_visible\n"
                        "0,1,2,30,1\n1,-3,0.5,90,0.2\n2,4,-1,0,0.8\n";
    return p;
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string path = fuzz::writeInput(data + 1, size - 1, "recorded.bin");
  constexpr int kFrames = 3;
  fuzz::expectCleanErrors([&] {
    switch (data[0] % 6) {
      case 0:
        readOdometryCsv(path, kFrames);
        break;
      case 1:
        readHeadingCsv(path, kFrames);
        break;
      case 2: {
        ScoreOptions o;
        o.truth_csv = truthCsv();
        o.estimates_csv = path;
        scoreEstimates(o);
        break;
      }
      case 3:
        readPoseCsv(path);
        break;
      case 4:
        readImageFile(path, ImageColor::kBgr);
        break;
      default:
        readImageFile(path, ImageColor::kGrey, "mask");
    }
  });
  return 0;
}
