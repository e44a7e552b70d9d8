// Bad input, as a new user gives it: every case runs the real `omnipitch` binary in a
// process of its own, in a fresh folder, under a memory limit and a hang guard, and must
// end with its exit code (2: usage, 1: bad data), one line on stderr that names what is
// wrong (CLI11 adds "Run with --help ..." to a usage error), and nothing left behind.

#include <zlib.h>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "subprocess.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;
using omnipitch::test::Outcome;
using omnipitch::test::runBinary;
using omnipitch::test::slurp;
using omnipitch::test::sourcePath;

namespace {

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    out.insert(fs::relative(e.path(), dir).string());
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

// What a case writes into its folder before the run.
using Setup = std::function<void(const fs::path& dir)>;

void write(const fs::path& p, const std::string& content) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << content;
}

nlohmann::json shipped(const std::string& relative) {
  return nlohmann::json::parse(std::ifstream(sourcePath(relative)));
}

// A shipped JSON file, changed by `edit`, written as `name`.
Setup edited(const std::string& relative, const std::string& name,
             std::function<void(nlohmann::json&)> edit) {
  return [=](const fs::path& dir) {
    nlohmann::json j = shipped(relative);
    edit(j);
    write(dir / name, j.dump(1));
  };
}

// The standard scene with absolute paths and no robots (quick to load), changed by `edit`,
// as s.json.
Setup scene(std::function<void(nlohmann::json&)> edit) {
  return [=](const fs::path& dir) {
    nlohmann::json j = shipped("scenes/standard.json");
    j["field"] = sourcePath("scenes/fields/msl2023.json");
    j["mirror"] = sourcePath("scenes/mirrors/default.json");
    j["camera_robot"]["body_asset"] = sourcePath("scenes/assets/camera_robot_body.gltf");
    j["goal_asset"] = sourcePath("scenes/assets/goal.gltf");
    j["robots"] = nlohmann::json::array();
    edit(j);
    write(dir / "s.json", j.dump(1));
  };
}

Setup files(std::vector<std::pair<std::string, std::string>> named) {
  return [=](const fs::path& dir) {
    for (const auto& [name, content] : named) write(dir / name, content);
  };
}

Setup both(Setup a, Setup b) {
  return [=](const fs::path& dir) {
    a(dir);
    b(dir);
  };
}

// A shard folder `sw` whose sweep.json is a real one changed by `edit`.
Setup sweepFolder(std::function<void(nlohmann::json& definition, nlohmann::json& points)> edit) {
  return [=](const fs::path& dir) {
    nlohmann::json def = {
        {"scene", "scenes/standard.json"},
        {"params", {{{"path", "mirror.a_m"}, {"from", 0.002}, {"to", 0.003}, {"steps", 2}}}},
        {"points", 2},
        {"frames", 10},
        {"seed", nullptr},
        {"shard", {{"index", 0}, {"count", 1}}},
        {"inputs", {{"version", "0.1.0"}}}};
    nlohmann::json points = nlohmann::json::array();
    edit(def, points);
    write(dir / "sw" / "sweep.json", def.dump(1));
    write(dir / "sw" / "points.json", points.dump(1));
  };
}

struct BadCase {
  std::string name;
  Setup setup;  // may be empty
  std::vector<std::string> args;
  int code;
  std::string says;  // the first line of stderr holds this
  std::string input = "";
};

constexpr int kUsage = 2, kData = 1;

const std::string kField = sourcePath("scenes/fields/msl2023.json");
const std::string kMirror = sourcePath("scenes/mirrors/default.json");
const std::string kScene = sourcePath("scenes/standard.json");
const std::string kLabFrame = sourcePath("data/real/cnc-lab-2015/log-image-0001.png");
const std::string kCarpet = sourcePath("scenes/real/cnc-lab-2015/calib-carpet.json");
// The scene s.json of scene(), its first frame rendered: where a scene's error shows.
const std::vector<std::string> kRenderOneFrame = {"render", "s.json",   "--out",
                                                  "o",      "--frames", "1"};

// A grey frame of `width` x `height` pixels as `name` (PNG or JPEG by its extension).
Setup greyFrame(const std::string& name, int width, int height) {
  return [=](const fs::path& dir) {
    cv::imwrite((dir / name).string(), cv::Mat(height, width, CV_8UC3, cv::Scalar(90, 90, 90)));
  };
}

// The CRC of the PNG chunk at byte `at` of `png` (its length, type, data, CRC) computed
// again over its type and data: a chunk changed on purpose that still checks.
void rewriteChunkCrc(std::string& png, std::size_t at) {
  std::uint32_t length = 0;
  for (int k = 0; k < 4; ++k) length = (length << 8) | std::uint8_t(png[at + k]);
  const auto crc = static_cast<std::uint32_t>(
      crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(&png[at + 4]), length + 4));
  for (int k = 0; k < 4; ++k) png[at + 8 + length + k] = static_cast<char>(crc >> (24 - 8 * k));
}

// The lab's first frame, its bytes changed by `edit`, as `name`; and the same frame as JPEG.
Setup labFrame(const std::string& name, std::function<void(std::string&)> edit, bool jpeg = false) {
  return [=](const fs::path& dir) {
    std::string bytes;
    if (jpeg) {
      std::vector<std::uint8_t> encoded;
      cv::imencode(".jpg", cv::imread(kLabFrame), encoded);
      bytes.assign(encoded.begin(), encoded.end());
    } else {
      std::ifstream in(kLabFrame, std::ios::binary);
      bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    edit(bytes);
    write(dir / name, bytes);
  };
}

std::vector<std::string> localize(const std::vector<std::string>& more) {
  std::vector<std::string> a = {"localize", "--mirror", kMirror, "--field", kField};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

void runCases(const std::vector<BadCase>& cases, const std::string& group) {
  for (const BadCase& c : cases) {
    const fs::path dir = omnipitch::test::scratchDir("bad_input/" + group + "/" + c.name);
    if (c.setup) c.setup(dir);
    const std::set<std::string> before = listing(dir);
    const Outcome o = runBinary(c.args, dir, c.input);
    const std::vector<std::string> err = lines(o.err);
    INFO(c.name << ": exit " << o.code << ", stderr:\n" << o.err);
    CHECK_FALSE(o.hung);
    CHECK(o.code == c.code);
    REQUIRE_FALSE(err.empty());
    CHECK_THAT(err.front(), Catch::Contains(c.says));
    // One line that says it; a usage error's hint to --help aside.
    CHECK((err.size() == 1 ||
           (err.size() == 2 && err[1] == "Run with --help for more information.")));
    CHECK(listing(dir) == before);
  }
}

}  // namespace

TEST_CASE("bad input: field, mirror and scene specs") {
  runCases(
      {
          {"field missing",
           {},
           {"localize", "--mirror", kMirror, "--field", "nope.json", "x.png"},
           kData,
           "nope.json: cannot open"},
          {"field is a folder",
           [](const fs::path& d) { fs::create_directories(d / "f.json"); },
           {"localize", "--mirror", kMirror, "--field", "f.json", "x.png"},
           kData,
           "f.json: is a folder"},
          {"field malformed",
           files({{"f.json", "{\"length_m\": "}}),
           {"localize", "--mirror", kMirror, "--field", "f.json", "x.png"},
           kData,
           "f.json: malformed JSON at line 1, column 14: the text ends before the JSON does"},
          {"field number overflow",
           files({{"f.json", "{\"length_m\": 1e999}"}}),
           {"localize", "--mirror", kMirror, "--field", "f.json", "x.png"},
           kData,
           "f.json: malformed JSON: the number 1e999 lies beyond a double's range"},
          {"field that is junk",
           files({{"f.json", "{\"length_m\": 22,\n  ,}"}}),
           {"localize", "--mirror", kMirror, "--field", "f.json", "x.png"},
           kData,
           "f.json: malformed JSON at line 2, column 3: unexpected ','"},
          {"field unknown key",
           edited("scenes/fields/msl2023.json", "f.json", [](auto& j) { j["lenght_m"] = 22; }),
           {"localize", "--mirror", kMirror, "--field", "f.json", "x.png"},
           kData,
           "'lenght_m': unknown key"},
          {"field 4000 m long",
           edited("scenes/fields/msl2023.json", "f.json",
                  [](auto& j) {
                    j["length_m"] = 4000;
                    j["width_m"] = 2000;
                  }),
           {"localize", "--mirror", kMirror, "--field", "f.json", "x.png"},
           kData,
           "'length_m' = 4000 must be smaller than the largest field"},
          {"field width a string",
           edited("scenes/fields/msl2023.json", "f.json", [](auto& j) { j["width_m"] = "14"; }),
           {"localize", "--mirror", kMirror, "--field", "f.json", "x.png"},
           kData,
           "'width_m': expected a number"},
          {"field negative line width",
           edited("scenes/fields/msl2023.json", "f.json",
                  [](auto& j) { j["line_width_m"] = -0.1; }),
           {"localize", "--mirror", kMirror, "--field", "f.json", "x.png"},
           kData,
           "line_width_m"},
          {"field 25 markings",
           edited("scenes/fields/msl2023.json", "f.json",
                  [](auto& j) {
                    for (int i = 0; i < 25; ++i)
                      j["markings"].push_back({{"from", {0, 0}}, {"to", {1, 0}}});
                  }),
           {"localize", "--mirror", kMirror, "--field", "f.json", "x.png"},
           kData,
           "markings"},
          {"mirror 100000 px wide",
           edited("scenes/mirrors/default.json", "m.json", [](auto& j) { j["width"] = 100000; }),
           {"mirror", "info", "m.json"},
           kData,
           "'width' = 100000: expected a pixel count 1 .. 16384"},
          {"mirror without a_m",
           edited("scenes/mirrors/default.json", "m.json", [](auto& j) { j.erase("a_m"); }),
           {"mirror", "info", "m.json"},
           kData,
           "'a_m': missing"},
          {"mirror focal length 0",
           edited("scenes/mirrors/default.json", "m.json", [](auto& j) { j["focal_px"] = 0; }),
           {"mirror", "info", "m.json"},
           kData,
           "focal_px"},
          {"scene unknown key",
           scene([](auto& j) { j["colour"] = 1; }),
           {"render", "s.json", "--out", "o"},
           kData,
           "'colour': unknown key"},
          // Numbers that parse but are not physical (scenes/README.md lists each bound).
          {"odometry noise of 1e300 m per m", scene([](auto& j) {
             j["odometry"] = {{"translation_sigma_per_m", 1e300}};
           }),
           kRenderOneFrame, kData, "translation_sigma_per_m': expected 0 .. 1 m per m"},
          {"odometry rotation noise of 1e300", scene([](auto& j) {
             j["odometry"] = {{"rotation_sigma_per_rad", 1e300}};
           }),
           kRenderOneFrame, kData, "rotation_sigma_per_rad': expected 0 .. 1 rad per rad"},
          {"heading sensor of 1e300 degrees", scene([](auto& j) {
             j["heading_sensor"] = {{"sigma_deg", 1e300}};
           }),
           kRenderOneFrame, kData, "sigma_deg': expected > 0 .. 180 degrees"},
          {"odometry slip at frame 1e8", scene([](auto& j) {
             j["odometry"] = {{"slips", {{{"frame", 100000000}, {"frames", 5}, {"scale", 1.5}}}}};
           }),
           kRenderOneFrame, kData, "(a frame of the path)"},
          {"200 000 odometry slips", scene([](auto& j) {
             j["odometry"] = {{"slips", nlohmann::json::array()}};
             for (int k = 0; k < 200000; ++k)
               j["odometry"]["slips"].push_back({{"frame", 1}, {"frames", 1}, {"scale", 1.5}});
           }),
           kRenderOneFrame, kData, "200000 slips, more than the path's"},
          {"scene crawling at 5e-7 m/s",
           scene([](auto& j) { j["camera_robot"]["waypoints"]["speed_m_s"] = 5e-7; }),
           kRenderOneFrame, kData, "more than 360000 frames"},
          {"scene at 1e8 frames/s",
           scene([](auto& j) { j["camera_robot"]["waypoints"]["fps"] = 1e8; }), kRenderOneFrame,
           kData, "more than 360000 frames"},
          {"scene pose off the field",
           scene([](auto& j) {
             j["camera_robot"].erase("waypoints");
             j["camera_robot"]["poses"] = {{1e30, 0, 0}};
           }),
           {"render", "s.json", "--out", "o"},
           kData,
           "outside the field's surroundings"},
          {"scene pose of two numbers",
           scene([](auto& j) {
             j["camera_robot"].erase("waypoints");
             j["camera_robot"]["poses"] = {{1, 2}};
           }),
           {"render", "s.json", "--out", "o"},
           kData,
           "is not [x_m, y_m, theta_deg]"},
          {"scene field missing",
           scene([](auto& j) { j["field"] = "nope.json"; }),
           {"render", "s.json", "--out", "o"},
           kData,
           "nope.json"},
          {"scene seed negative",
           scene([](auto& j) { j["seed"] = -1; }),
           {"render", "s.json", "--out", "o"},
           kData,
           "seed"},
          {"scene is a list",
           files({{"s.json", "[1, 2]"}}),
           {"render", "s.json", "--out", "o"},
           kData,
           "s.json: the document must be a JSON object"},
          {"scene with a mirror and a camera",
           scene([](auto& j) { j["camera"] = sourcePath("scenes/cameras/spherical.json"); }),
           {"render", "s.json", "--out", "o"},
           kData,
           "exactly one of 'mirror'"},
          {"scene camera of an unknown shape",
           scene([](auto& j) {
             j.erase("mirror");
             j["camera"] = shipped("scenes/cameras/spherical.json");
             j["camera"]["profile"]["shape"] = "toroidal";
           }),
           {"render", "s.json", "--out", "o"},
           kData,
           "profile.shape"},
          {"camera file whose sphere is smaller than its rim",
           edited("scenes/cameras/spherical.json", "c.json",
                  [](auto& j) { j["profile"]["radius_m"] = 0.01; }),
           {"render", kScene, "--camera", "c.json", "--out", "o"},
           kData,
           "c.json: field 'profile.radius_m'"},
          {"render --calib without --height",
           {},
           {"render", kScene, "--calib", kCarpet, "--size", "640x480", "--out", "o"},
           kData,
           "--calib needs --height"},
          {"render --calib with a bad --size",
           {},
           {"render", kScene, "--calib", kCarpet, "--height", "0.8", "--size", "640by480", "--out",
            "o"},
           kData,
           "--size 640by480: expected WIDTHxHEIGHT"},
          {"render --calib into an image that lacks its center",
           {},
           {"render", kScene, "--calib", kCarpet, "--height", "0.8", "--size", "100x100", "--out",
            "o"},
           kData,
           "center lies outside"},
          {"render --calib below the robot's mast",
           {},
           {"render", kScene, "--calib", kCarpet, "--height", "0.6", "--size", "640x480", "--out",
            "o"},
           kData,
           "above the camera's viewpoint"},
          {"render --camera and --calib",
           {},
           {"render", kScene, "--camera", "c.json", "--calib", kCarpet, "--out", "o"},
           kUsage,
           "excludes"},
      },
      "specs");
}

TEST_CASE("bad input: glTF assets") {
  const auto body = [](std::function<void(nlohmann::json&)> edit) {
    return both(edited("scenes/assets/camera_robot_body.gltf", "body.gltf", edit),
                scene([](auto& j) { j["camera_robot"]["body_asset"] = "body.gltf"; }));
  };
  const std::vector<std::string> render = {"render", "s.json", "--out", "o", "--frames", "1"};
  runCases(
      {
          {"a node that is its own child", body([](auto& j) { j["nodes"][0]["children"] = {0}; }),
           render, kData, "node 0 is its own ancestor"},
          {"two nodes in a cycle", body([](auto& j) {
             j["nodes"][0]["children"] = {1};
             j["nodes"].push_back({{"children", {0}}});
           }),
           render, kData, "is its own ancestor"},
          {"a mesh index out of range", body([](auto& j) { j["nodes"][0]["mesh"] = 99; }), render,
           kData, "body.gltf: mesh index 99 out of range"},
          {"an accessor index out of range",
           body([](auto& j) { j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 99; }),
           render, kData, "accessor index 99 out of range"},
          {"a count past the buffer",
           body([](auto& j) { j["accessors"][0]["count"] = 1000000000; }), render, kData,
           "body.gltf"},
          {"not JSON", both(files({{"body.gltf", "glTF?"}}), scene([](auto& j) {
                              j["camera_robot"]["body_asset"] = "body.gltf";
                            })),
           render, kData, "body.gltf: cannot load glTF"},
          {"no scene", body([](auto& j) {
             j.erase("scenes");
             j.erase("scene");
           }),
           render, kData, "body.gltf: glTF has no scene"},
      },
      "gltf");
}

TEST_CASE("bad input: images, masks and CSV files") {
  runCases(
      {
          {"frame missing", {}, localize({"x.png"}), kData, "x.png: cannot read the image"},
          {"frame is text", files({{"x.png", "not a picture"}}), localize({"x.png"}), kData,
           "x.png: cannot read the image"},
          // The decoders' own lines (libpng's "Read Error", "IDAT: CRC error", "IDAT: invalid
          // distance too far back", libjpeg's "Premature end of JPEG file", "Corrupt JPEG
          // data") and OpenCV's size assertion never show.
          {"frame empty", files({{"x.png", ""}}), localize({"x.png"}), kData,
           "x.png: cannot read the image: the file is empty"},
          {"frame cut short", labFrame("x.png", [](std::string& b) { b.resize(5000); }),
           localize({"x.png"}), kData, "x.png: cannot read the image (a PNG): truncated"},
          {"frame with a damaged chunk",
           labFrame("x.png", [](std::string& b) { b[b.find("IDAT") + 10] ^= 0x5a; }),
           localize({"x.png"}), kData, "fails its CRC check"},
          {"frame whose pixels do not inflate, its CRCs right",
           labFrame("x.png",
                    [](std::string& b) {
                      // 300 bytes of the first IDAT's compressed data flipped, its CRC again.
                      const std::size_t at = b.find("IDAT") - 4;
                      for (std::size_t k = 100; k < 400; ++k) b[at + 8 + k] ^= 0x5a;
                      rewriteChunkCrc(b, at);
                    }),
           localize({"x.png"}), kData,
           "x.png: cannot read the image (a PNG): damaged, its compressed pixels do not decode"},
          {"JPEG frame whose compressed pixels are corrupt",
           labFrame(
               "x.jpg",
               [](std::string& b) {
                 for (std::size_t k = b.size() / 2; k < b.size() / 2 + 300; ++k) b[k] ^= 0x37;
               },
               true),
           localize({"x.jpg"}), kData,
           "x.jpg: cannot read the image (a JPEG): damaged, its compressed pixels are corrupt"},
          {"frame of 65535 x 65535 px",
           labFrame("x.png",
                    [](std::string& b) {
                      // IHDR's width and height, and its CRC over type and data again.
                      b.replace(16, 8, std::string("\x00\x00\xff\xff\x00\x00\xff\xff", 8));
                      rewriteChunkCrc(b, 8);
                    }),
           localize({"x.png"}), kData, "its header says 65535x65535 px, expected 1 to 16384"},
          // Frames that are not the calibration's: the carpet's is for 640x480.
          {"frame of 512x384 px for a 640x480 calibration",
           greyFrame("x.png", 512, 384),
           {"localize", "--calib", kCarpet, "--field", kField, "x.png"},
           kData,
           "x.png: the frame is 512x384 px, " + kCarpet + " is for 640x480 px frames"},
          {"frame of 1x1 px",
           greyFrame("x.png", 1, 1),
           {"track", "--calib", kCarpet, "--field", kField, "x.png"},
           kData,
           "x.png: the frame is 1x1 px"},
          {"frame of 2048x1536 px",
           greyFrame("x.png", 2048, 1536),
           {"localize", "--calib", kCarpet, "--field", kField, "x.png"},
           kData,
           "the frame is 2048x1536 px"},
          {"frame of 16384x1 px",
           greyFrame("x.png", 16384, 1),
           {"localize", "--calib", kCarpet, "--field", kField, "x.png"},
           kData,
           "the frame is 16384x1 px"},
          {"frame of 1024x767 px",
           greyFrame("x.png", 1024, 767),
           {"localize", "--calib", kCarpet, "--field", kField, "x.png"},
           kData,
           "the frame is 1024x767 px"},
          {"JPEG frame of 720x477 px",
           greyFrame("x.jpg", 720, 477),
           {"calib", "refine", "x.jpg", "--calib", kCarpet, "--field", kField, "--out", "c.json"},
           kData,
           "x.jpg: the frame is 720x477 px"},
          {"JPEG frame cut short",
           labFrame(
               "x.jpg", [](std::string& b) { b.resize(b.size() / 2); }, true),
           localize({"x.jpg"}), kData, "x.jpg: cannot read the image (a JPEG): truncated"},
          {"frame of another size than the mirror's",
           {},
           localize({kLabFrame}),
           kData,
           "the mirror spec says 1024x768"},
          {"mask of another size",
           [](const fs::path& d) {
             cv::imwrite((d / "m.png").string(), cv::Mat(48, 64, CV_8U, cv::Scalar(255)));
           },
           {"localize", "--calib", kCarpet, "--field", kField, "--mask", "m.png", kLabFrame},
           kData,
           "m.png: the mask is 64x48, the images 640x480"},
          {"poses CSV with a fourth column",
           files({{"p.csv", "x_m,y_m,theta_deg\n1,2,3,4\n"}}),
           {"render", kScene, "--out", "o", "--poses", "p.csv"},
           kData,
           "p.csv: line 2"},
          {"poses CSV without its header",
           files({{"p.csv", "1,2,3\n"}}),
           {"render", kScene, "--out", "o", "--poses", "p.csv"},
           kData,
           "p.csv: line 1: expected the header"},
          {"poses CSV empty",
           files({{"p.csv", ""}}),
           {"render", kScene, "--out", "o", "--poses", "p.csv"},
           kData,
           "p.csv: empty file"},
          {"poses CSV with a word",
           files({{"p.csv", "x_m,y_m,theta_deg\n1,two,3\n"}}),
           {"render", kScene, "--out", "o", "--poses", "p.csv"},
           kData,
           "p.csv: line 2"},
          {"odometry CSV with a word",
           files({{"o.csv", "frame,dx_m,dy_m,dtheta_deg\n0,a,0,0\n"}}),
           {"track", "--calib", kCarpet, "--field", kField, "--odometry", "o.csv", kLabFrame},
           kData,
           "o.csv"},
          {"odometry CSV of a 1e6 m step",
           files({{"o.csv", "frame,dx_m,dy_m,dtheta_deg\n0,1e6,0,0\n"}}),
           {"track", "--calib", kCarpet, "--field", kField, "--odometry", "o.csv", kLabFrame},
           kData,
           "o.csv: line 2: column dx_m: 1e+06, expected -10 .. 10 (a robot moves at most 10 m"},
          {"odometry CSV of a 1e300 degree turn",
           files({{"o.csv", "frame,dx_m,dy_m,dtheta_deg\n0,0,0,1e300\n"}}),
           {"track", "--calib", kCarpet, "--field", kField, "--odometry", "o.csv", kLabFrame},
           kData,
           "column dtheta_deg: 1e+300, expected -360 .. 360"},
          {"heading CSV of a 1e300 degree sigma",
           files({{"h.csv", "frame,theta_deg,sigma_deg\n0,10,1e300\n"}}),
           {"track", "--calib", kCarpet, "--field", kField, "--heading", "h.csv", kLabFrame},
           kData,
           "h.csv: line 2: column sigma_deg: expected > 0 .. 180 degrees"},
          {"track --initial 1e9 m away",
           {},
           {"track", "--calib", kCarpet, "--field", kField, "--initial", "1e9,0,0", kLabFrame},
           kData,
           "--initial 1e9,0,0: the pose lies off the field and its surroundings"},
          {"track --initial heading 1e300 degrees",
           {},
           {"track", "--calib", kCarpet, "--field", kField, "--initial", "0,0,1e300", kLabFrame},
           kUsage,
           "expected a heading of -360 .. 360 degrees"},
          {"odometry CSV of fewer rows than frames",
           files({{"o.csv", "frame,dx_m,dy_m,dtheta_deg\n"}}),
           {"track", "--calib", kCarpet, "--field", kField, "--odometry", "o.csv", kLabFrame},
           kData,
           "o.csv"},
          {"radial samples CSV with text",
           files({{"s.csv", "radius_px,distance_m\n10,x\n"}}),
           {"calib", "fit", "--samples", "s.csv", "--center", "320,240", "--out", "c.json"},
           kData,
           "s.csv"},
          {"radial samples CSV without its header",
           files({{"s.csv", "10,0.5\n"}}),
           {"calib", "fit", "--samples", "s.csv", "--center", "320,240", "--out", "c.json"},
           kData,
           "s.csv"},
      },
      "images_csv");
}

TEST_CASE("bad input: calibrations, distance tables and OCamCalib files") {
  const auto carpet = [](std::function<void(nlohmann::json&)> edit) {
    return edited("scenes/real/cnc-lab-2015/calib-carpet.json", "c.json", [=](auto& j) {
      j.erase("mask");
      edit(j);
    });
  };
  const std::vector<std::string> compare = {"calib", "compare", "c.json", kCarpet};
  const std::vector<std::string> ocam = {"calib", "import-ocam", "o.txt", "--height",
                                         "0.7",   "--out",       "c.json"};
  const std::string ocam_good_head =
      "5 -150 0 0.002 0 0\n"
      "3 100 10 1\n"
      "240 320\n"
      "1 0 0\n";
  runCases(
      {
          {"calibration reach 1e300 px", carpet([](auto& j) { j["max_radius_px"] = 1e300; }),
           compare, kData, "c.json: field 'max_radius_px': expected a radius in (0, 23170]"},
          {"calibration of another type", carpet([](auto& j) { j["type"] = "ocam"; }), compare,
           kData, "c.json: field 'type'"},
          {"calibration with too few coefficients",
           carpet([](auto& j) { j["coefficients_m"] = {1.0}; }), compare, kData,
           "'coefficients_m'"},
          {"calibration center of one number", carpet([](auto& j) { j["center_px"] = {1.0}; }),
           compare, kData, "'center_px'"},
          {"calibration mask missing",
           edited("scenes/real/cnc-lab-2015/calib-carpet.json", "c.json",
                  [](auto& j) { j["mask"] = "nope.png"; }),
           {"localize", "--calib", "c.json", "--field", kField, kLabFrame},
           kData,
           "nope.png"},
          {"calibration tilt of 45 degrees", carpet([](auto& j) {
             j["tilt"] = {{"viewpoint_height_m", 0.7}, {"about_x_deg", 45}, {"about_y_deg", 0}};
           }),
           compare, kData, "'tilt'"},
          {"compare step 1e-20 px",
           {},
           {"calib", "compare", "--step", "1e-20", kCarpet, kCarpet},
           kUsage,
           "--step: '1e-20': expected a number in [0.01, 100]"},
          {"distance table empty",
           files({{"t.txt", ""}}),
           {"calib", "fit", "--table", "t.txt", "--center", "320,240", "--out", "c.json"},
           kData,
           "t.txt"},
          {"distance table with a word",
           files({{"t.txt", "1 2 3\n4 five 6\n"}}),
           {"calib", "fit", "--table", "t.txt", "--center", "320,240", "--out", "c.json"},
           kData,
           "t.txt"},
          {"distance table ragged",
           files({{"t.txt", "1 2 3\n4 5\n"}}),
           {"calib", "fit", "--table", "t.txt", "--center", "320,240", "--out", "c.json"},
           kData,
           "t.txt"},
          {"OCamCalib file truncated", files({{"o.txt", "5 -150 0 0.002 0 0\n"}}), ocam, kData,
           "o.txt: the inverse polynomial is missing"},
          {"OCamCalib image of 1e10 rows", files({{"o.txt", ocam_good_head + "1e10 640\n"}}), ocam,
           kData, "o.txt: the image size (height, width): expected whole pixel counts"},
          {"OCamCalib with a word", files({{"o.txt", "5 -150 zero 0.002 0 0\n"}}), ocam, kData,
           "o.txt: line 1: expected numbers"},
          {"OCamCalib count of 1e19 coefficients",
           files({{"o.txt", "1e19 -150 0\n" + ocam_good_head.substr(ocam_good_head.find('\n') + 1) +
                                "480 640\n"}}),
           ocam, kData,
           "o.txt: the direct polynomial: expected a count and that many coefficients"},
          {"OCamCalib file missing", {}, ocam, kData, "o.txt: cannot open"},
      },
      "calibrations");
}

TEST_CASE("bad input: sweep folders") {
  const std::vector<std::string> merge = {"sweep-merge", "sw", "--out", "m"};
  runCases(
      {
          {"no sweep.json", files({{"sw/points.json", "[]"}}), merge, kData,
           "sw/sweep.json: cannot open"},
          {"steps 0", sweepFolder([](auto& d, auto&) { d["params"][0]["steps"] = 0; }), merge,
           kData, "field 'params.0.steps': expected 1 .. 1000"},
          {"no parameters",
           sweepFolder([](auto& d, auto&) { d["params"] = nlohmann::json::array(); }), merge, kData,
           "field 'params': expected a list of one or two parameters"},
          {"points not the product of the steps",
           sweepFolder([](auto& d, auto&) { d["points"] = 7; }), merge, kData,
           "field 'points': expected 2"},
          {"a parameter without its path",
           sweepFolder([](auto& d, auto&) { d["params"][0].erase("path"); }), merge, kData,
           "'params.0.path': missing"},
          {"points.json not a list",
           sweepFolder([](auto&, auto& p) { p = nlohmann::json::object(); }), merge, kData,
           "points.json: expected a list of points"},
          {"a point index out of range", sweepFolder([](auto&, auto& p) {
             p.push_back({{"index", 5}, {"values", {0.002}}});
           }),
           merge, kData, "point 0 of the list"},
          {"points not run yet", sweepFolder([](auto&, auto&) {}), merge, kData,
           "2 of 2 points are missing or failed: points 0, 1 not run yet in sw"},
          {"a shard index past the count",
           sweepFolder([](auto& d, auto&) { d["shard"]["index"] = 4; }), merge, kData,
           "field 'shard.index': expected 0 .. 0, got 4"},
          {"a point's values off the grid", sweepFolder([](auto&, auto& p) {
             p.push_back({{"index", 1}, {"values", {0.0025}}, {"error", "x"}});
           }),
           merge, kData, "'values' [0.0025] are not the grid's [0.003] at point 1"},
          {"a failed point without its message", sweepFolder([](auto&, auto& p) {
             p.push_back({{"index", 0}, {"values", {0.002}}, {"error", ""}});
           }),
           merge, kData, "'error' expected the message of the point's failure"},
          {"sweep.json malformed", files({{"sw/sweep.json", "{"}, {"sw/points.json", "[]"}}), merge,
           kData, "sw/sweep.json: malformed JSON"},
      },
      "sweeps");
}

TEST_CASE("bad input: flags, standard input and outputs") {
  runCases(
      {
          {"NaN body radius",
           {},
           localize({"--body-radius", "nan", "x.png"}),
           kUsage,
           "--body-radius: 'nan': expected a finite number"},
          {"body radius beyond the reach",
           {},
           {"localize", "--calib", kCarpet, "--field", kField, "--body-radius", "90", kLabFrame},
           kData,
           "the robot's body radius 90 m"},
          {"frames not a number",
           {},
           {"eval", kScene, "--out", "o", "--frames", "nan"},
           kUsage,
           "--frames"},
          {"shard with trailing text",
           {},
           {"sweep", kScene, "--param", "mirror.a_m=0.002:0.003:2", "--shard", "0/4x", "--out",
            "s"},
           kUsage,
           "--shard: '0/4x'"},
          {"sweep calibration to 1e12 m",
           {},
           {"sweep", kScene, "--param", "calib.max_distance_m=1e12:1e12:1", "--out", "s"},
           kData,
           "expected (0, 100] metres"},
          {"sweep of an unknown path",
           {},
           {"sweep", kScene, "--param", "mirror.colour=1:2:2", "--out", "s"},
           kData,
           "colour"},
          {"sweep steps not whole",
           {},
           {"sweep", kScene, "--param", "mirror.a_m=0.002:0.003:2.5", "--out", "s"},
           kUsage,
           "STEPS must be a whole number"},
          {"--fit with a trailing comma",
           {},
           {"calib", "refine", kLabFrame, "--calib", kCarpet, "--field", kField, "--out", "c.json",
            "--fit", "center,"},
           kUsage,
           "'center,': an empty item"},
          {"--laws with an empty item",
           {},
           {"calib", "bootstrap", kLabFrame, "--field", kField, "--out", "c.json", "--laws",
            "hyperbolic,,tangent"},
           kUsage,
           "an empty item"},
          {"Canny thresholds with a word",
           {},
           localize({"--canny-thresholds", "10,abc", "x.png"}),
           kUsage,
           "--canny-thresholds: '10,abc'"},
          {"mask radius 1e30 px",
           {},
           {"calib", "mask", kLabFrame, "--center", "320,240", "--radius", "1e30", "--out",
            "m.png"},
           kUsage,
           "--radius: '1e30'"},
          {"render pose 1e30 m away",
           {},
           {"render", kScene, "--out", "o", "--pose", "1e30,0,0"},
           kData,
           "outside the field's surroundings"},
          {"render on an OpenGL backend there is none of",
           {},
           {"render", kScene, "--out", "o", "--gl", "vulkan"},
           kUsage,
           "--gl: 'vulkan' is no OpenGL backend; expected osmesa, egl or auto"},
          {"render pose NaN",
           {},
           {"render", kScene, "--out", "o", "--pose", "nan,0,0"},
           kData,
           "--pose: expected X,Y,THETA_DEG"},
          {"render more frames than poses",
           {},
           {"render", kScene, "--out", "o", "--pose", "0,0,0", "--frames", "2"},
           kData,
           "--frames 2: only 1 poses"},
          {"stress scene of 1e6 frames",
           {},
           {"stress-scene", kScene, "--out", "x.json", "--frames", "1000000"},
           kUsage,
           "--frames"},
          {"eval threads 100",
           {},
           {"eval", kScene, "--out", "o", "--threads", "100"},
           kUsage,
           "--threads"},
          {"tracker gate below zero",
           {},
           {"track", "--calib", kCarpet, "--field", kField, "--gate-mahalanobis", "-1", kLabFrame},
           kData,
           "tracker option 'gate_mahalanobis' = -1: expected > 0"},
          {"tracker frames not whole",
           {},
           {"track", "--calib", kCarpet, "--field", kField, "--lost-frames", "2.5", kLabFrame},
           kUsage,
           "--lost-frames: tracker option 'lost_frames' = 2.5: expected a whole number"},
          {"sweep of a tracker option without --track",
           {},
           {"sweep", kScene, "--param", "tracker.fit_sigma_m=0.01:0.1:2", "--out", "s"},
           kData,
           "a tracker option; the sweep must track"},
          {"unknown command", {}, {"localise"}, kUsage, "'localise'"},
          {"project: two numbers",
           {},
           {"mirror", "project", kMirror},
           kData,
           "stdin line 1: expected three numbers",
           "1 2\n"},
          {"project: words",
           {},
           {"mirror", "project", kMirror},
           kData,
           "stdin line 1: expected three numbers",
           "a b c\n"},
          {"ground: a number too large",
           {},
           {"mirror", "ground", kMirror},
           kData,
           "stdin line 1: expected two numbers",
           "1e400 2\n"},
          {"ground: a third number",
           {},
           {"mirror", "ground", kMirror},
           kData,
           "stdin line 2",
           "500 300\n500 300 1\n"},
          {"no frames",
           {},
           {"eval", kScene, "--frames", "0", "--out", "o"},
           kUsage,
           "--frames: '0': expected a whole number from 1 to 2147483647"},
          {"output folder is a file",
           files({{"o", "mine"}}),
           {"render", kScene, "--out", "o", "--pose", "0,0,0"},
           kData,
           "o: exists and is not a folder"},
          {"output onto a device",
           {},
           {"mirror", "calibrate", kMirror, "--out", "/dev/full"},
           kData,
           "/dev/full: exists and is not a regular file"},
          {"output into a missing folder",
           {},
           {"mirror", "calibrate", kMirror, "--out", "no/such/c.json"},
           kData,
           "no/such/c.json: cannot write"},
      },
      "flags");
}

// A folder `name` whose lock a run holds (this test process, for the test's length): flocks
// are per open file, so the binary's own flock on the lock file is refused.
std::vector<int> held_locks;
Setup heldFolder(const std::string& name) {
  return [=](const fs::path& dir) {
    fs::create_directories(dir / name);
    const int fd =
        ::open((dir / name / ".omnipitch-lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    REQUIRE(fd >= 0);
    REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
    held_locks.push_back(fd);
  };
}

TEST_CASE("bad input: output paths") {
  const std::vector<std::string> refine = {"calib", "refine",  kLabFrame, "--calib",
                                           kCarpet, "--field", kField};
  const auto with = [](std::vector<std::string> a, const std::vector<std::string>& more) {
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  const std::vector<std::string> score = {"score", "--truth", "t.csv", "--estimates",
                                          "e.csv", "--field", kField};
  runCases(
      {
          {"render into the root",
           {},
           {"render", kScene, "--out", "/", "--pose", "0,0,0"},
           kData,
           "/: the filesystem's root; not an output folder"},
          {"eval into the root",
           {},
           {"eval", kScene, "--out", "/", "--frames", "1"},
           kData,
           "/: the filesystem's root"},
          {"score into the root",
           {},
           with(score, {"--out", "/"}),
           kData,
           "/: the filesystem's root"},
          {"sweep into the root",
           {},
           {"sweep", kScene, "--param", "mirror.a_m=0.002:0.003:2", "--out", "/tmp/.."},
           kData,
           "/tmp/..: the filesystem's root"},
          {"eval into a folder under the root",
           {},
           {"eval", kScene, "--out", "/tmp", "--frames", "1"},
           kData,
           "/tmp: a folder directly under the root"},
          {"a scene into a system folder",
           {},
           {"stress-scene", "--base", kScene, "--out", "/etc/stress.json"},
           kData,
           "--out /etc/stress.json: its folder is in the system's folder /etc"},
          {"render into an eval folder",
           files({{"o/summary.json", "{}"},
                  {"o/report.md", "# eval"},
                  {"o/.omnipitch-owner", "eval\n"}}),
           {"render", kScene, "--out", "o", "--pose", "0,0,0"},
           kData,
           "o: holds the results of `omnipitch eval`; `omnipitch render` would mix"},
          {"score into a render folder of before owner files",
           files({{"o/truth.csv", "frame,x_m,y_m,theta_deg,circle_visible\n"}}),
           with(score, {"--out", "o"}), kData, "o: holds the results of `omnipitch render`"},
          {"score into a folder a run holds", heldFolder("o"), with(score, {"--out", "o"}), kData,
           "o: in use by another run"},
          {"sweep-merge into its shard",
           sweepFolder([](auto&, auto&) {}),
           {"sweep-merge", "sw", "--out", "sw/."},
           kData,
           "--out sw/.: is the shard folder sw or lies inside it"},
          {"--report equal to --out",
           {},
           with(refine, {"--out", "c.json", "--report", "./c.json"}),
           kData,
           "--out c.json and --report ./c.json: the same file"},
          {"--report the root",
           {},
           with(refine, {"--out", "c.json", "--report", "/"}),
           kData,
           "--report /: exists and is not a regular file"},
          {"--report inside --overlays",
           files({{"ov/notes.txt", "the overlays of last week"}}),
           {"calib", "bootstrap", kLabFrame, "--field", kField, "--out", "c.json", "--report",
            "ov/r.json", "--overlays", "ov"},
           kData,
           "--report ov/r.json and --overlays ov: one lies inside the other"},
          {"a calibration over a frame",
           files({{"c.json", "\x89PNG\r\n\x1a\nxxxx"}}),
           {"mirror", "calibrate", kMirror, "--out", "c.json"},
           kData,
           "--out c.json: exists and holds something other than a JSON file"},
          {"a mask over a JSON file",
           files({{"m.png", "{\"center\": 1}"}}),
           {"calib", "mask", kLabFrame, "--center", "320,240", "--radius", "200", "--out", "m.png"},
           kData,
           "--out m.png: exists and holds something other than a PNG image"},
          {"debug pictures into a file",
           files({{"d", "x"}}),
           {"localize", "--calib", kCarpet, "--field", kField, "--debug-dir", "d", kLabFrame},
           kData,
           "d: exists and is not a folder"},
      },
      "outputs");
  for (const int fd : held_locks) ::close(fd);
  held_locks.clear();
}

// Not bad input, but the same contract: stderr holds the project's words only. Ceres logged
// every step its linear solver could not take as a glog warning ("W20261224 07:13:35 ...
// levenberg_marquardt_strategy.cc:115] Linear solver failure ..."): 46 lines on this
// bootstrap at degree 12 (0 at 8). [long]: the bootstrap runs under the sanitizers in the CLI's
// "calib bootstrap at one degree..."; what it logs does not change under them.
TEST_CASE("calib bootstrap's stderr holds its progress, and no library's log lines", "[long]") {
  const fs::path dir = omnipitch::test::scratchDir("bad_input/quiet_bootstrap");
  std::vector<std::string> args = {"calib", "bootstrap"};
  for (int i = 1; i <= 4; ++i)
    args.push_back(sourcePath("data/real/cnc-lab-2015/log-image-000" + std::to_string(i) + ".png"));
  const std::string ours = sourcePath("scenes/real/cnc-lab-2015/");
  args.insert(args.end(), {"--field", ours + "field.json", "--mask", ours + "mask.png", "--out",
                           "c.json", "--degree", "12"});
  // A real run of seconds, not a bad input: a hang guard of minutes.
  const Outcome o = omnipitch::test::finishBinary(omnipitch::test::startBinary(args, dir), 600);
  INFO(o.err);
  REQUIRE(o.code == 0);
  CHECK_THAT(o.err, Catch::Contains("refine: "));  // its own progress
  // The calibration is for the frames it came from.
  const nlohmann::json written = nlohmann::json::parse(std::ifstream(dir / "c.json"));
  CHECK(written["image_size_px"] == nlohmann::json({640, 480}));
  for (const std::string& line : lines(o.err)) {
    INFO(line);
    // glog's prefix: a severity letter, the date (YYYYMMDD, or MMDD in older glogs), a space.
    const std::size_t space = line.find(' ');
    const bool glog = (space == 5 || space == 9) &&
                      std::string("IWEF").find(line[0]) != std::string::npos &&
                      std::all_of(line.begin() + 1, line.begin() + static_cast<long>(space),
                                  [](char c) { return c >= '0' && c <= '9'; });
    CHECK_FALSE(glog);
  }
}
