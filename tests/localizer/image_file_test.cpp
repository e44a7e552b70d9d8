// readImageFile against OpenCV's own encoders and decoders: what they write reads back pixel
// for pixel, by content whatever the name, and every kind of PNG and JPEG decodes to
// cv::imread's pixels; files cut short, damaged or of absurd size are refused with the
// file, its format and the fault named.

#include "omnipitch/localizer/image_file.hpp"

#include <zlib.h>
#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>

#include "omnipitch/common/error.hpp"
#include "test_paths.hpp"

using namespace omnipitch;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

std::string bytesOf(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path writeBytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

// A frame with structure in every channel: a gradient, a circle, text-like bars.
cv::Mat testFrame() {
  cv::Mat f(48, 64, CV_8UC3);
  for (int v = 0; v < f.rows; ++v) {
    for (int u = 0; u < f.cols; ++u) f.at<cv::Vec3b>(v, u) = cv::Vec3b(u * 4, v * 5, (u + v) * 2);
  }
  cv::circle(f, {30, 22}, 12, cv::Scalar(255, 255, 255), 2);
  return f;
}

std::string chunk(const std::string& type, const std::string& data) {
  std::string c;
  const auto put32 = [&c](std::uint32_t x) {
    for (int s = 24; s >= 0; s -= 8) c.push_back(static_cast<char>((x >> s) & 0xff));
  };
  put32(static_cast<std::uint32_t>(data.size()));
  c += type + data;
  const std::string crc_over = type + data;
  put32(static_cast<std::uint32_t>(crc32(crc32(0L, Z_NULL, 0),
                                         reinterpret_cast<const Bytef*>(crc_over.data()),
                                         static_cast<uInt>(crc_over.size()))));
  return c;
}

// A PNG whose header claims `width` x `height`, its CRCs right.
std::string pngHeaderOnly(std::uint32_t width, std::uint32_t height) {
  std::string ihdr;
  for (const std::uint32_t x : {width, height}) {
    for (int s = 24; s >= 0; s -= 8) ihdr.push_back(static_cast<char>((x >> s) & 0xff));
  }
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", "x") +
         chunk("IEND", "");
}

// testFrame() written by OpenCV as f.png, f.bmp and f.jpg in `dir`.
void writeEncodings(const fs::path& dir) {
  for (const char* name : {"f.png", "f.bmp", "f.jpg"})
    cv::imwrite((dir / name).string(), testFrame());
}

}  // namespace

TEST_CASE("an image reads back pixel for pixel, by its content whatever its name") {
  const fs::path dir = test::scratchDir("image_file/good");
  const cv::Mat frame = testFrame();
  writeEncodings(dir);
  fs::copy_file(dir / "f.bmp", dir / "bmp_named.png", fs::copy_options::overwrite_existing);
  for (const char* name : {"f.png", "f.bmp", "bmp_named.png"}) {
    INFO(name);
    const cv::Mat back = readImageFile((dir / name).string(), ImageColor::kBgr);
    REQUIRE(back.size() == frame.size());
    CHECK(cv::norm(back, frame, cv::NORM_INF) == 0);
  }
  // JPEG is lossy: within a few levels on average.
  const cv::Mat jpeg = readImageFile((dir / "f.jpg").string(), ImageColor::kBgr);
  REQUIRE(jpeg.size() == frame.size());
  CHECK(cv::norm(jpeg, frame, cv::NORM_L1) / double(frame.total() * 3) < 4.0);
  cv::Mat grey;
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  const cv::Mat grey_back = readImageFile((dir / "f.png").string(), ImageColor::kGrey);
  REQUIRE(grey_back.type() == CV_8UC1);
  CHECK(cv::norm(grey_back, grey, cv::NORM_INF) <= 1);
}

// A PNG of `type` (PNG_COLOR_TYPE_*: 0 grey, 3 palette) and `depth` bits whose one IDAT
// chunk holds `idat`, with a palette when `palette` is not empty; its CRCs right.
std::string pngFile(std::uint32_t width, std::uint32_t height, int depth, int type,
                    const std::string& idat, const std::string& palette = "") {
  std::string ihdr;
  for (const std::uint32_t x : {width, height}) {
    for (int s = 24; s >= 0; s -= 8) ihdr.push_back(static_cast<char>((x >> s) & 0xff));
  }
  ihdr += std::string{static_cast<char>(depth), static_cast<char>(type), 0, 0, 0};
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) +
         (palette.empty() ? "" : chunk("PLTE", palette)) + chunk("IDAT", idat) + chunk("IEND", "");
}

// The raw rows (each with its filter byte) deflated, as an IDAT holds them.
std::string deflated(const std::string& rows) {
  std::string packed(compressBound(static_cast<uLong>(rows.size())), '\0');
  uLongf size = static_cast<uLongf>(packed.size());
  compress(reinterpret_cast<Bytef*>(packed.data()), &size,
           reinterpret_cast<const Bytef*>(rows.data()), static_cast<uLong>(rows.size()));
  packed.resize(size);
  return packed;
}

// A JPEG whose entropy-coded data (after the start of scan) is flipped over 100 bytes.
std::string corruptScan(std::string jpeg) {
  const std::size_t scan = jpeg.find("\xff\xda");
  for (std::size_t k = scan + 40; k < scan + 140 && k + 2 < jpeg.size(); ++k) jpeg[k] ^= 0x37;
  return jpeg;
}

TEST_CASE("PNG and JPEG files decode to OpenCV's own pixels, whatever their kind") {
  const fs::path dir = test::scratchDir("image_file/kinds");
  const cv::Mat frame = testFrame();
  cv::Mat grey, bgra, deep, deep_grey;
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(frame, bgra, cv::COLOR_BGR2BGRA);
  bgra.col(5).setTo(cv::Scalar(10, 20, 30, 0));  // transparent pixels keep their colour
  frame.convertTo(deep, CV_16UC3, 257.0, 3.0);
  grey.convertTo(deep_grey, CV_16UC1, 250.0);
  for (const auto& [name, image] : {std::pair{"colour.png", frame},
                                    {"grey.png", grey},
                                    {"bgra.png", bgra},
                                    {"deep.png", deep},
                                    {"deep_grey.png", deep_grey},
                                    {"colour.jpg", frame},
                                    {"grey.jpg", grey}})
    cv::imwrite((dir / name).string(), image);
  // Kinds OpenCV does not write: a palette of three colours, and one bit a pixel.
  writeBytes(dir / "palette.png",
             pngFile(4, 2, 8, 3, deflated(std::string("\0\0\1\2\1\0\2\2\1\0", 10)),
                     std::string("\xff\0\0\0\xff\0\x20\x40\x80", 9)));
  writeBytes(dir / "bits.png", pngFile(9, 2, 1, 0, deflated(std::string("\0\xa5\x80\0\x3c\0", 6))));
  fs::copy_file(test::sourcePath("data/real/cnc-lab-2015/log-image-0001.png"), dir / "lab.png",
                fs::copy_options::overwrite_existing);
  for (const char* name : {"colour.png", "grey.png", "bgra.png", "deep.png", "deep_grey.png",
                           "palette.png", "bits.png", "lab.png", "colour.jpg", "grey.jpg"}) {
    for (const auto& [color, flag] : {std::pair{ImageColor::kBgr, cv::IMREAD_COLOR},
                                      {ImageColor::kGrey, cv::IMREAD_GRAYSCALE}}) {
      INFO(name << (color == ImageColor::kGrey ? " as grey" : " as colour"));
      const cv::Mat ours = readImageFile((dir / name).string(), color);
      const cv::Mat opencv = cv::imread((dir / name).string(), flag);
      REQUIRE(!opencv.empty());
      REQUIRE(ours.type() == opencv.type());
      REQUIRE(ours.size() == opencv.size());
      CHECK(cv::norm(ours, opencv, cv::NORM_INF) == 0);
    }
  }
}

TEST_CASE("an image file cut short, damaged or of absurd size is refused, naming what is wrong") {
  const fs::path dir = test::scratchDir("image_file/bad");
  writeEncodings(dir);
  const std::string png = bytesOf(dir / "f.png"), jpg = bytesOf(dir / "f.jpg"),
                    bmp = bytesOf(dir / "f.bmp");
  std::string flipped = png;
  flipped[png.find("IDAT") + 10] ^= 0x5a;
  const struct {
    std::string name, bytes, says;
  } cases[] = {
      {"empty.png", "", "the file is empty (a PNG, JPEG or BMP file expected)"},
      {"text.png", "not a picture", "not an image of a known format"},
      {"cut.png", png.substr(0, png.size() / 2), "(a PNG): truncated, chunk 'IDAT' at byte 33"},
      {"cut_header.png", png.substr(0, 14),
       "(a PNG): truncated, it ends inside a chunk's header at byte 8"},
      {"no_end.png", png.substr(0, png.size() - 12), "(a PNG): truncated, it ends before its IEND"},
      {"crc.png", flipped, "(a PNG): damaged, chunk 'IDAT' at byte 33 fails its CRC check"},
      {"huge.png", pngHeaderOnly(65535, 65535),
       "(a PNG): its header says 65535x65535 px, expected 1 to 16384 px a side"},
      {"zero.png", pngHeaderOnly(0, 10), "its header says 0x10 px"},
      {"cut.jpg", jpg.substr(0, jpg.size() / 2), "(a JPEG): truncated, it does not end with"},
      {"inflate.png", pngFile(4, 2, 8, 0, std::string("\x78\x9c\xff\xff\xff\xff", 6)),
       "(a PNG): damaged, its compressed pixels do not decode"},
      {"scan.jpg", corruptScan(jpg), "(a JPEG): damaged, its compressed pixels are corrupt"},
      {"cut.bmp", bmp.substr(0, bmp.size() / 2), "(a BMP): truncated, its 64x48 pixels need"},
      {"cut_header.bmp", bmp.substr(0, 20), "(a BMP): truncated, it ends inside its headers"},
      // Found by fuzzing: an info header of 13 bytes, the file 27 long (its bit depth at
      // bytes 28 and 29 was read past the end).
      {"info13.bmp",
       std::string("BM\xc6\x00\x01,,,,\x00\x36\xe1\x00\x24\x0d", 15) + std::string(12, '\0'),
       "(a BMP): damaged, its info header of 13 bytes is no BMP's"},
  };
  for (const auto& c : cases) {
    INFO(c.name);
    const fs::path p = writeBytes(dir / c.name, c.bytes);
    CHECK_THROWS_WITH(readImageFile(p.string(), ImageColor::kBgr),
                      Contains(p.string() + ": cannot read the image") && Contains(c.says));
  }
  CHECK_THROWS_WITH(readImageFile((dir / "none.png").string(), ImageColor::kGrey, "mask"),
                    Contains("none.png: cannot read the mask: no such file"));
  CHECK_THROWS_AS(readImageFile(dir.string(), ImageColor::kBgr), InputError);
}
