#include "omnipitch/localizer/image_file.hpp"

#include <png.h>
#include <zlib.h>
#include <opencv2/imgcodecs.hpp>

#include <csetjmp>
#include <cstdint>
#include <cstdio>  // jpeglib.h needs FILE
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "omnipitch/common/error.hpp"
#include "omnipitch/common/file_io.hpp"

#include <jpeglib.h>

namespace omnipitch {

namespace {

using Bytes = std::string;

std::uint32_t bigEndian32(const Bytes& b, std::size_t at) {
  return std::uint32_t(std::uint8_t(b[at])) << 24 | std::uint32_t(std::uint8_t(b[at + 1])) << 16 |
         std::uint32_t(std::uint8_t(b[at + 2])) << 8 | std::uint32_t(std::uint8_t(b[at + 3]));
}
std::uint32_t bigEndian16(const Bytes& b, std::size_t at) {
  return std::uint32_t(std::uint8_t(b[at])) << 8 | std::uint32_t(std::uint8_t(b[at + 1]));
}
std::uint32_t littleEndian32(const Bytes& b, std::size_t at) {
  return std::uint32_t(std::uint8_t(b[at])) | std::uint32_t(std::uint8_t(b[at + 1])) << 8 |
         std::uint32_t(std::uint8_t(b[at + 2])) << 16 |
         std::uint32_t(std::uint8_t(b[at + 3])) << 24;
}
std::uint32_t littleEndian16(const Bytes& b, std::size_t at) {
  return std::uint32_t(std::uint8_t(b[at])) | std::uint32_t(std::uint8_t(b[at + 1])) << 8;
}

// Bad data, in one message: the file, what it was read as, its format and what is wrong.
struct Fail {
  const std::string& path;
  const std::string& what;
  const char* format;
  [[noreturn]] void operator()(const std::string& problem) const {
    throw InputError(path + ": cannot read the " + what + " (" + format + "): " + problem);
  }
};

void checkSides(const Fail& fail, long long width, long long height) {
  if (width < 1 || height < 1 || width > kMaxImageSidePx || height > kMaxImageSidePx) {
    fail("its header says " + std::to_string(width) + "x" + std::to_string(height) +
         " px, expected 1 to " + std::to_string(kMaxImageSidePx) + " px a side");
  }
}

std::string chunkName(const Bytes& b, std::size_t at) {
  std::string name = b.substr(at, 4);
  for (char& c : name) {
    if (c < 0x20 || c > 0x7e) c = '?';
  }
  return "'" + name + "'";
}

// PNG (ISO/IEC 15948): the signature, then chunks of length, type, data and a CRC-32 over
// type and data.
void checkPng(const Bytes& b, const Fail& fail) {
  std::size_t at = 8;
  bool idat = false;
  for (int index = 0;; ++index) {
    if (at + 12 > b.size()) {
      fail(at == b.size()
               ? "truncated, it ends before its IEND chunk"
               : "truncated, it ends inside a chunk's header at byte " + std::to_string(at));
    }
    const std::uint32_t length = bigEndian32(b, at);
    const std::string name = chunkName(b, at + 4);
    if (length > 0x7fffffffu || at + 12 + length > b.size()) {
      fail("truncated, chunk " + name + " at byte " + std::to_string(at) + " holds " +
           std::to_string(length) + " bytes, the file ends " + std::to_string(b.size() - at - 8) +
           " bytes after its header");
    }
    const auto* data = reinterpret_cast<const Bytef*>(b.data() + at + 4);
    const std::uint32_t crc =
        static_cast<std::uint32_t>(crc32(crc32(0L, Z_NULL, 0), data, length + 4));
    if (crc != bigEndian32(b, at + 8 + length)) {
      fail("damaged, chunk " + name + " at byte " + std::to_string(at) + " fails its CRC check");
    }
    const std::string type = b.substr(at + 4, 4);
    if (index == 0) {
      if (type != "IHDR" || length != 13) fail("damaged, its first chunk is not IHDR");
      checkSides(fail, bigEndian32(b, at + 8), bigEndian32(b, at + 12));
    }
    idat = idat || type == "IDAT";
    at += 12 + length;
    if (type == "IEND") break;
  }
  if (!idat) fail("damaged, it has no IDAT chunk, no pixels");
}

// JPEG (ITU T.81): SOI, marker segments up to the frame header (SOFn) that gives the size,
// and EOI at the end (zero bytes after it are allowed).
void checkJpeg(const Bytes& b, const Fail& fail) {
  std::size_t end = b.size();
  while (end > 2 && b[end - 1] == '\0') --end;
  if (end < 4 || std::uint8_t(b[end - 2]) != 0xff || std::uint8_t(b[end - 1]) != 0xd9)
    fail("truncated, it does not end with the end-of-image marker FF D9");
  std::size_t at = 2;
  for (;;) {
    while (at < end && std::uint8_t(b[at]) == 0xff && at + 1 < end &&
           std::uint8_t(b[at + 1]) == 0xff)
      ++at;  // fill bytes
    if (at + 4 > end || std::uint8_t(b[at]) != 0xff)
      fail("damaged, no frame header (SOF marker) before byte " + std::to_string(at));
    const std::uint8_t marker = std::uint8_t(b[at + 1]);
    const std::uint32_t length = bigEndian16(b, at + 2);
    if (length < 2 || at + 2 + length > end)
      fail("damaged, the marker segment at byte " + std::to_string(at) + " runs past the end");
    const bool frame_header =
        marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc;
    if (frame_header) {
      if (length < 8) fail("damaged, its frame header is too short");
      checkSides(fail, bigEndian16(b, at + 7), bigEndian16(b, at + 5));
      return;
    }
    if (marker == 0xda) fail("damaged, its scan starts before a frame header");
    at += 2 + length;
  }
}

// BMP: the 14-byte file header ("BM", the pixels' offset) and the info header; an
// uncompressed one must hold all its rows.
void checkBmp(const Bytes& b, const Fail& fail) {
  if (b.size() < 26) fail("truncated, it ends inside its headers");
  const std::uint32_t offset = littleEndian32(b, 10), info = littleEndian32(b, 14);
  // The info header: OS/2's of 12 bytes, or one of 16 and more (Windows' 40, OS/2 2's up to
  // 64, 108, 124) whose first 16 hold the size and the bit depth.
  if (info != 12 && info < 16)
    fail("damaged, its info header of " + std::to_string(info) +
         " bytes is no BMP's (12, or 16 and more)");
  if (14 + std::size_t(info) > b.size()) fail("truncated, it ends inside its headers");
  long long width, height;
  std::uint32_t bits, compression = 0;
  if (info == 12) {  // OS/2 BITMAPCOREHEADER
    width = littleEndian16(b, 18);
    height = littleEndian16(b, 20);
    bits = littleEndian16(b, 24);
  } else {
    width = static_cast<std::int32_t>(littleEndian32(b, 18));
    height = static_cast<std::int32_t>(littleEndian32(b, 22));
    bits = littleEndian16(b, 28);
    compression = info >= 20 ? littleEndian32(b, 30) : 0;
  }
  checkSides(fail, width, height < 0 ? -height : height);
  if (compression == 0) {  // BI_RGB: rows padded to 4 bytes
    const long long row = (width * bits + 31) / 32 * 4;
    const long long needed = offset + row * (height < 0 ? -height : height);
    if (needed > static_cast<long long>(b.size())) {
      fail("truncated, its " + std::to_string(width) + "x" +
           std::to_string(height < 0 ? -height : height) + " pixels need " +
           std::to_string(needed) + " bytes, the file has " + std::to_string(b.size()));
    }
  }
}

// The decoders are called directly, not through cv::imdecode, for their messages: libpng
// and libjpeg print their errors and warnings on stderr unless told otherwise, and libjpeg
// only warns of corrupt compressed data and goes on with a damaged image. Both are set up
// as OpenCV's own readers set them up (the same libraries, the same transforms), so the
// pixels are cv::imdecode's; an EXIF orientation is not applied (a calibrated camera's
// frames are used as its sensor wrote them). Between each setjmp and its longjmp only C
// objects live.

struct PngSource {
  const Bytes* bytes;
  std::size_t at = 0;
};

void pngError(png_structp png, png_const_charp) { png_longjmp(png, 1); }
void pngWarning(png_structp, png_const_charp) {}  // benign (an sRGB profile's name, say)
void pngRead(png_structp png, png_bytep to, png_size_t n) {
  auto* source = static_cast<PngSource*>(png_get_io_ptr(png));
  if (source->at + n > source->bytes->size()) png_error(png, "truncated");
  std::memcpy(to, source->bytes->data() + source->at, n);
  source->at += n;
}

// The header and the transforms to 8-bit BGR or grey (those of OpenCV's PngDecoder).
bool pngStart(png_structp png, png_infop info, PngSource* source, bool grey) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_read_fn(png, source, pngRead);
  png_read_info(png, info);
  const int depth = png_get_bit_depth(png, info), type = png_get_color_type(png, info);
  if (depth == 16) png_set_strip_16(png);
  png_set_strip_alpha(png);
  if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if ((type & PNG_COLOR_MASK_COLOR) == 0 && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if ((type & PNG_COLOR_MASK_COLOR) != 0 && !grey)
    png_set_bgr(png);
  else if (!grey)
    png_set_gray_to_rgb(png);
  else
    png_set_rgb_to_gray(png, 1, 0.299, 0.587);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  return true;
}

bool pngRows(png_structp png, png_infop info, png_bytep* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

cv::Mat decodePng(const Bytes& bytes, bool grey, const Fail& fail) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, pngError, pngWarning);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  struct Release {
    png_structp* png;
    png_infop* info;
    ~Release() { png_destroy_read_struct(png, info, nullptr); }
  } release{&png, &info};
  if (info == nullptr) fail("the PNG decoder could not start");
  PngSource source{&bytes};
  if (!pngStart(png, info, &source, grey)) fail("damaged, its header does not decode");
  const int channels = grey ? 1 : 3;
  cv::Mat image(static_cast<int>(png_get_image_height(png, info)),
                static_cast<int>(png_get_image_width(png, info)), CV_8UC(channels));
  if (png_get_rowbytes(png, info) != image.step[0])
    fail("its pixel format does not convert to 8-bit grey or colour");
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.rows));
  for (int y = 0; y < image.rows; ++y) rows[static_cast<std::size_t>(y)] = image.ptr(y);
  if (!pngRows(png, info, rows.data())) fail("damaged, its compressed pixels do not decode");
  return image;
}

struct JpegErrors {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  int warnings = 0;
};

void jpegError(j_common_ptr c) { std::longjmp(reinterpret_cast<JpegErrors*>(c->err)->jump, 1); }
void jpegMessage(j_common_ptr c, int level) {
  if (level < 0) ++reinterpret_cast<JpegErrors*>(c->err)->warnings;  // corrupt data
}
void jpegOutput(j_common_ptr) {}

bool jpegStart(jpeg_decompress_struct* d, JpegErrors* errors, const Bytes& bytes, bool grey) {
  if (setjmp(errors->jump)) return false;
  jpeg_create_decompress(d);
  jpeg_mem_src(d, reinterpret_cast<const unsigned char*>(bytes.data()),
               static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(d, TRUE);
  if (d->num_components == 4) return false;  // CMYK: no camera's
  d->out_color_space = grey ? JCS_GRAYSCALE : JCS_EXT_BGR;
  d->out_color_components = grey ? 1 : 3;
  jpeg_start_decompress(d);
  return true;
}

bool jpegRows(jpeg_decompress_struct* d, JpegErrors* errors, cv::Mat* image) {
  if (setjmp(errors->jump)) return false;
  while (d->output_scanline < d->output_height) {
    JSAMPROW row = image->ptr(static_cast<int>(d->output_scanline));
    jpeg_read_scanlines(d, &row, 1);
  }
  jpeg_finish_decompress(d);
  return true;
}

cv::Mat decodeJpeg(const Bytes& bytes, bool grey, const Fail& fail) {
  jpeg_decompress_struct d{};
  JpegErrors errors{};
  d.err = jpeg_std_error(&errors.manager);
  errors.manager.error_exit = jpegError;
  errors.manager.emit_message = jpegMessage;
  errors.manager.output_message = jpegOutput;
  struct Release {
    jpeg_decompress_struct* d;
    ~Release() { jpeg_destroy_decompress(d); }
  } release{&d};
  if (!jpegStart(&d, &errors, bytes, grey))
    fail(d.num_components == 4 ? "a CMYK JPEG, expected a grey or colour one"
                               : "damaged, its header does not decode");
  cv::Mat image(static_cast<int>(d.output_height), static_cast<int>(d.output_width),
                CV_8UC(grey ? 1 : 3));
  if (!jpegRows(&d, &errors, &image) || errors.warnings > 0)
    fail("damaged, its compressed pixels are corrupt");
  return image;
}

}  // namespace

cv::Mat readImageFile(const std::string& path, ImageColor color, const std::string& what) {
  const auto fail = [&](const std::string& problem) {
    throw InputError(path + ": cannot read the " + what + ": " + problem);
  };
  const char* expected = " (a PNG, JPEG or BMP file expected)";
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail("no such file");
  if (std::filesystem::is_directory(path, ec)) fail("it is a folder");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > std::uintmax_t(std::numeric_limits<int>::max()))
    fail(std::to_string(size) + " bytes, more than any image's 2 GiB");
  const Bytes bytes = readTextFile(path);
  const auto starts = [&](const char* magic, std::size_t n) {
    return bytes.size() >= n && bytes.compare(0, n, magic, n) == 0;
  };
  if (bytes.empty()) fail(std::string("the file is empty") + expected);
  const bool grey = color == ImageColor::kGrey;
  if (starts("\x89PNG\r\n\x1a\n", 8)) {
    const Fail png{path, what, "a PNG"};
    checkPng(bytes, png);
    return decodePng(bytes, grey, png);
  }
  if (starts("\xff\xd8\xff", 3)) {
    const Fail jpeg{path, what, "a JPEG"};
    checkJpeg(bytes, jpeg);
    return decodeJpeg(bytes, grey, jpeg);
  }
  if (starts("BM", 2)) {
    checkBmp(bytes, Fail{path, what, "a BMP"});
  } else {
    fail(std::string("not an image of a known format") + expected);
  }
  const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
  // OpenCV's own BMP reader: it prints nothing.
  cv::Mat image = cv::imdecode(raw, grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
  if (image.empty()) fail("its pixels do not decode (the file is damaged)");
  return image;
}

}  // namespace omnipitch
