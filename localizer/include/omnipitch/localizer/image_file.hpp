#pragma once
// Frames and masks read from files, checked before a decoder sees them (OpenCV answers an
// oversized header with an assertion that names no file), then decoded by libpng and
// libjpeg with handlers that print nothing (their defaults print their errors and warnings
// on stderr, and libjpeg only warns of corrupt data) and BMP by OpenCV.

#include <opencv2/core.hpp>

#include <string>

#include "omnipitch/mirror/mirror_spec.hpp"  // kMaxImageSidePx

namespace omnipitch {

/// How readImageFile gives the pixels: 8-bit BGR, or 8-bit grey.
enum class ImageColor { kBgr, kGrey };

/// Reads a PNG, JPEG or BMP image, told apart by its first bytes (not its name). Before
/// decoding, the file's structure is checked: a PNG's chunks (each whole, its CRC right,
/// IHDR first, IDAT, IEND last), a JPEG's markers up to its frame header and its end
/// marker, a BMP's headers and that its pixels are all there; and both sides are between
/// 1 and kMaxImageSidePx. The pixels are cv::imread's for every kind of PNG (grey, palette,
/// colour, alpha, 1 to 16 bits) and JPEG, but an EXIF orientation is not applied: a
/// calibrated camera's frames are used as its sensor wrote them. Throws InputError naming
/// `path` and what is wrong (empty, truncated, damaged — compressed data that does not
/// decode, or that libjpeg finds corrupt — of another format, too large). `what` names the
/// image in messages ("image", "mask").
cv::Mat readImageFile(const std::string& path, ImageColor color, const std::string& what = "image");

}  // namespace omnipitch
