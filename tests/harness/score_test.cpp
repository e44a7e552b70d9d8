// Scoring another program's poses: a hand-made estimates file whose errors are known.

#include "omnipitch/harness/score_estimates.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "test_paths.hpp"

namespace omnipitch {
namespace {

using Catch::Matchers::Contains;

std::string write(const std::filesystem::path& dir, const std::string& name,
                  const std::string& text) {
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST_CASE("scoring a hand-made estimates file gives the errors it was made with") {
  const auto dir = test::scratchDir("score");
  const std::string truth = write(dir, "truth.csv",
                                  "frame,x_m,y_m,theta_deg,circle_visible\n"
                                  "0,1.0,2.0,30.0,1.0\n"
                                  "1,-3.0,0.5,90.0,0.2\n"
                                  "2,4.0,-1.0,0.0,0.8\n"
                                  "3,0.0,0.0,0.0,0.0\n");
  // Frame 0 exact; frame 1 30 cm and 2 degrees off; frame 2 its twin (the wrong half);
  // frame 3 missing, by image name as localize writes it.
  const std::string est = write(dir, "est.csv",
                                "image,x_m,y_m,theta_deg,other\n"
                                "out/frame_000000.png,1.0,2.0,30.0,a\n"
                                "\"out/frame,000001.png\",-3.0,0.8,92.0,b\n"
                                "out/frame_000002.png,-4.0,1.0,180.0,c\n");
  ScoreOptions o;
  o.truth_csv = truth;
  o.estimates_csv = est;
  const EvalResult unfolded = scoreEstimates(o);
  REQUIRE(unfolded.records.size() == 4);
  CHECK(unfolded.summary.frames == 4);
  CHECK(unfolded.summary.with_pose == 3);
  CHECK(unfolded.summary.successes == 2);  // frames 0 and 1; the twin is 8.2 m off
  CHECK(unfolded.records[1].score.absolute.position_m == Approx(0.3).margin(1e-9));
  CHECK(unfolded.records[1].score.absolute.heading_deg == Approx(2.0).margin(1e-9));
  CHECK(unfolded.records[2].score.absolute.position_m == Approx(2 * std::hypot(4.0, 1.0)));
  CHECK(unfolded.summary.position_m.max == Approx(2 * std::hypot(4.0, 1.0)));
  CHECK(unfolded.right_half_share == Approx(0.5));
  CHECK_FALSE(unfolded.records[3].ok);

  o.folded = true;
  const EvalResult folded = scoreEstimates(o);
  CHECK(folded.summary.successes == 3);  // the twin counts, folded
  CHECK(folded.summary.position_m.max == Approx(0.3).margin(1e-9));

  // track's half column: a pose whose half the tracker does not know is neither right nor
  // wrong (frame 1 on the right half, frame 2 on the wrong one, both unknown).
  o.folded = false;
  o.estimates_csv = write(dir, "track.csv",
                          "frame,x_m,y_m,theta_deg,half\n"
                          "0,1.0,2.0,30.0,known\n"
                          "1,-3.0,0.8,92.0,unknown\n"
                          "2,-4.0,1.0,180.0,unknown\n"
                          "3,,,,\n");
  const EvalResult halves = scoreEstimates(o);
  CHECK(halves.right_half_share == Approx(0.25));
  CHECK(halves.wrong_half_share == Approx(0.0));
  CHECK(halves.half_unknown_share == Approx(0.5));
  o.estimates_csv = write(dir, "track_bad.csv", "frame,x_m,y_m,theta_deg,half\n0,1,2,30,maybe\n");
  CHECK_THROWS_WITH(scoreEstimates(o), Contains("track_bad.csv: line 2: column half: 'maybe', "
                                                "expected known or unknown"));
}

TEST_CASE("bad estimates files are one clear error naming the file and the line") {
  const auto dir = test::scratchDir("score_bad");
  const std::string truth =
      write(dir, "truth2.csv", "frame,x_m,y_m,theta_deg,circle_visible\n0,1,2,3,1\n1,1,2,3,1\n");
  const auto refused = [&](const std::string& text, const std::string& says) {
    ScoreOptions o;
    o.truth_csv = truth;
    o.estimates_csv = write(dir, "bad.csv", text);
    CHECK_THROWS_WITH(scoreEstimates(o), Contains("bad.csv") && Contains(says));
  };
  refused("frame,x_m,y_m\n0,1,2\n", "no column theta_deg");
  refused("x_m,y_m,theta_deg\n1,2,3\n", "neither a frame nor an image");
  refused("frame,x_m,y_m,theta_deg\n0,1,2,3\n0,1,2,3\n", "line 3: frame 0 again");
  refused("frame,x_m,y_m,theta_deg\n7,1,2,3\n", "line 2: frame 7 is not in");
  refused("frame,x_m,y_m,theta_deg\n0,1,nan,3\n", "line 2: column y_m");
  refused("frame,x_m,y_m,theta_deg\n0,1,2\n", "line 2: 3 cells");
  // A frame and an image that name different frames: neither wins.
  refused("frame,image,x_m,y_m,theta_deg\n0,frame_000001.png,1,2,3\n",
          "line 2: frame 0 but image 'frame_000001.png' (frame 1): the columns disagree");
}

// What a spreadsheet's "CSV UTF-8" writes: a byte order mark before the header. Both
// columns where they agree, and an image name without an index beside a frame.
TEST_CASE("an estimates file from a spreadsheet scores as the same file without the mark") {
  const auto dir = test::scratchDir("score_bom");
  const std::string truth =
      write(dir, "truth.csv", "frame,x_m,y_m,theta_deg,circle_visible\n0,1,2,3,1\n1,1,2,3,1\n");
  ScoreOptions o;
  o.truth_csv = truth;
  o.estimates_csv =
      write(dir, "est.csv",
            "\xef\xbb\xbf"
            "frame,image,x_m,y_m,theta_deg\n0,frame_000000.png,1.1,2,3\n1,left.png,1,2,3\n");
  const EvalResult r = scoreEstimates(o);
  REQUIRE(r.records.size() == 2);
  CHECK(r.summary.with_pose == 2);
  CHECK(r.records[0].score.absolute.position_m == Approx(0.1).margin(1e-9));
  o.truth_csv = write(dir, "truth_bom.csv",
                      "\xef\xbb\xbf"
                      "frame,x_m,y_m,theta_deg,circle_visible\n0,1,2,3,1\n1,1,2,3,1\n");
  CHECK(scoreEstimates(o).summary.with_pose == 2);
}

}  // namespace omnipitch
