#include "hndp/trainer/image_file.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "png_pixel_data.h"

namespace hndp::trainer {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw ImageFileError(path + ": " + what);
}

uint32_t Be32(const uint8_t* p) {
  return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | uint32_t(p[3]);
}

uint32_t Crc32(const uint8_t* p, size_t n) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) c = table[(c ^ p[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

// Every chunk inside the file with a good CRC, IHDR first, IEND last; a
// valid IHDR, PLTE before the image data of a palette image, and the image
// data exactly the header's rows (png_pixel_data.h).
ImageFileHeader CheckPng(const std::string& path, const std::vector<uint8_t>& b) {
  size_t at = 8;
  ImageFileHeader size;
  PngHeader header;
  bool first = true, palette = false;
  std::vector<uint8_t> idat;
  int idat_runs = 0;  // separate runs of IDAT chunks
  std::string previous;
  while (true) {
    if (at + 12 > b.size()) Fail(path, "truncated PNG (no IEND chunk)");
    const uint32_t len = Be32(&b[at]);
    if (len > b.size() - at - 12) Fail(path, "truncated PNG (a chunk runs past the end)");
    const std::string type(reinterpret_cast<const char*>(&b[at + 4]), 4);
    if (Crc32(&b[at + 4], len + 4) != Be32(&b[at + 8 + len]))
      Fail(path, "corrupt PNG (bad CRC in chunk " + type + ")");
    const uint8_t* data = &b[at + 8];
    if (first) {
      if (type != "IHDR") Fail(path, "corrupt PNG (IHDR is not the first chunk)");
      if (len != 13) Fail(path, "corrupt PNG (IHDR has " + std::to_string(len) + " bytes, not 13)");
      header.width = Be32(data);
      header.height = Be32(data + 4);
      header.bit_depth = data[8];
      header.colour_type = data[9];
      header.interlace = data[12];
      if (data[10] != 0 || data[11] != 0)
        Fail(path, "corrupt PNG (IHDR: unknown compression or filter method)");
      if (const std::string bad = PngHeaderError(header); !bad.empty())
        Fail(path, "corrupt PNG (IHDR: " + bad + ")");
      size.width = int(std::min<uint32_t>(header.width, 1u << 30));
      size.height = int(std::min<uint32_t>(header.height, 1u << 30));
      size.channels = (header.colour_type == 0 || header.colour_type == 4) ? 1 : 3;
      first = false;
    } else if (type == "PLTE") {
      if (!idat.empty()) Fail(path, "corrupt PNG (PLTE after the image data)");
      if (len == 0 || len % 3 != 0 || len > 768) Fail(path, "corrupt PNG (PLTE size)");
      palette = true;
    } else if (type == "IDAT") {
      if (header.colour_type == 3 && !palette)
        Fail(path, "corrupt PNG (a palette image without PLTE before its image data)");
      if (previous != "IDAT") ++idat_runs;
      idat.insert(idat.end(), data, data + len);
    }
    previous = type;
    at += 12 + len;
    if (type == "IEND") break;
  }
  // The size ceiling first: the caller names a 100000x100000 header.
  if (size.width < 1 || size.height < 1 || size.width > kMaxImageFileSide ||
      size.height > kMaxImageFileSide ||
      static_cast<long long>(size.width) * size.height > kMaxImagePixels)
    return size;
  if (idat_runs == 0) Fail(path, "corrupt PNG (no image data, IDAT)");
  if (idat_runs > 1) Fail(path, "corrupt PNG (IDAT chunks not one after another)");
  if (const std::string bad = PngPixelDataError(header, idat.data(), idat.size()); !bad.empty())
    Fail(path, "corrupt PNG (" + bad + ")");
  return size;
}

// Dimensions from the first SOFn segment; the file must end with EOI (FF D9).
ImageFileHeader CheckJpeg(const std::string& path, const std::vector<uint8_t>& b) {
  size_t end = b.size();
  while (end > 2 && b[end - 1] == 0) --end;  // some writers pad with zeros
  if (end < 4 || b[end - 2] != 0xFF || b[end - 1] != 0xD9)
    Fail(path, "truncated JPEG (no end-of-image marker)");
  size_t at = 2;
  while (at + 4 <= b.size()) {
    if (b[at] != 0xFF) Fail(path, "corrupt JPEG (bad segment marker)");
    const uint8_t m = b[at + 1];
    if (m == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    const size_t len = size_t(b[at + 2]) << 8 | b[at + 3];
    const bool sof = m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC;
    if (sof) {
      if (len < 8 || at + 2 + len > b.size()) break;
      // What libjpeg decodes without its own stderr lines: 8-bit Huffman
      // baseline, extended and progressive frames.
      if (m == 0xC3 || m == 0xC7 || m == 0xCB || m == 0xCF)
        Fail(path, "lossless JPEGs are not read; convert to PNG");
      if (m >= 0xC9) Fail(path, "arithmetic-coded JPEGs are not read; convert to PNG");
      if (m == 0xC5 || m == 0xC6) Fail(path, "hierarchical JPEGs are not read; convert to PNG");
      if (b[at + 4] != 8)
        Fail(path,
             std::to_string(b[at + 4]) + "-bit JPEGs are not read (8-bit only); convert to PNG");
      ImageFileHeader h;
      h.width = int(b[at + 7]) << 8 | b[at + 8];
      h.height = int(b[at + 5]) << 8 | b[at + 6];
      h.channels = b[at + 9] == 1 ? 1 : 3;
      return h;
    }
    if (m == 0xDA || len < 2) break;  // scan data before any frame header
    at += 2 + len;
  }
  Fail(path, "corrupt JPEG (no frame header)");
}

// Netpbm (P1..P6): header numbers, then enough pixel data for them.
ImageFileHeader CheckPnm(const std::string& path, const std::vector<uint8_t>& b) {
  const int kind = b[1] - '0';
  size_t at = 2;
  long long v[3] = {0, 0, 1};
  const int count = (kind == 1 || kind == 4) ? 2 : 3;
  auto skip = [&] {  // whitespace and # comments
    while (at < b.size() && (std::isspace(b[at]) || b[at] == '#'))
      if (b[at] == '#')
        while (at < b.size() && b[at] != '\n') ++at;
      else
        ++at;
  };
  for (int i = 0; i < count; ++i) {
    skip();
    if (at >= b.size() || !std::isdigit(b[at])) Fail(path, "truncated PGM/PPM header");
    while (at < b.size() && std::isdigit(b[at]) && v[i] < (1LL << 31))
      v[i] = v[i] * 10 + (b[at++] - '0');
  }
  if (v[2] < 1 || v[2] > 65535) Fail(path, "corrupt PGM/PPM header (maxval)");
  ImageFileHeader h;
  h.width = int(std::min<long long>(v[0], 1 << 30));
  h.height = int(std::min<long long>(v[1], 1 << 30));
  h.channels = (kind == 3 || kind == 6) ? 3 : 1;
  if (h.width < 1 || h.height < 1 || h.width > kMaxImageFileSide || h.height > kMaxImageFileSide)
    return h;  // the caller's ceiling check names the size
  const long long samples = (long long)h.width * h.height * h.channels;
  if (kind >= 4) {  // binary: one whitespace byte, then rows
    ++at;
    const long long row_bytes =
        kind == 4 ? (h.width + 7) / 8 : (long long)h.width * h.channels * (v[2] > 255 ? 2 : 1);
    if ((long long)(b.size() - std::min(at, b.size())) < row_bytes * h.height)
      Fail(path, "truncated PGM/PPM (pixel data ends early)");
  } else {  // ASCII: one number per sample (P1: one digit per pixel)
    long long n = 0;
    while (n < samples) {
      skip();
      if (at >= b.size()) Fail(path, "truncated PGM/PPM (pixel data ends early)");
      if (kind == 1) {
        ++at;
      } else {
        while (at < b.size() && !std::isspace(b[at])) ++at;
      }
      ++n;
    }
  }
  return h;
}

// BMP: dimensions from the info header, enough bytes for uncompressed rows.
ImageFileHeader CheckBmp(const std::string& path, const std::vector<uint8_t>& b) {
  if (b.size() < 30) Fail(path, "truncated BMP header");
  auto le32 = [&](size_t i) {
    return int32_t(uint32_t(b[i]) | uint32_t(b[i + 1]) << 8 | uint32_t(b[i + 2]) << 16 |
                   uint32_t(b[i + 3]) << 24);
  };
  ImageFileHeader h;
  const long long w = le32(18), hh = le32(22);
  h.width = int(std::clamp<long long>(w, -1, 1 << 30));
  h.height = int(std::clamp<long long>(hh < 0 ? -hh : hh, -1, 1 << 30));
  h.channels = 3;
  const int bpp = b[28] | b[29] << 8;
  const int compression = b.size() >= 34 ? le32(30) : 0;
  if ((compression == 0 || compression == 3) && h.width > 0 && h.height > 0 &&
      h.width <= kMaxImageFileSide && h.height <= kMaxImageFileSide) {
    const long long row = ((long long)h.width * bpp + 31) / 32 * 4;
    const long long offset = le32(10);
    if (offset < 0 || (long long)b.size() < offset + row * h.height)
      Fail(path, "truncated BMP (pixel data ends early)");
  }
  return h;
}

}  // namespace

ImageFileHeader CheckImageFile(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) Fail(path, "missing (or a broken symlink)");
  if (fs::is_directory(st)) Fail(path, "is a folder, expected a PNG or JPEG file");
  if (!fs::is_regular_file(st)) Fail(path, "not a regular file");
  const auto bytes = fs::file_size(path, ec);
  if (ec) Fail(path, "cannot read: " + ec.message());
  if (bytes == 0) Fail(path, "empty file, expected a PNG or JPEG image");
  if (bytes > uintmax_t(kMaxImageFileBytes))
    Fail(path, std::to_string(bytes) + " bytes; an image file may have at most " +
                   std::to_string(kMaxImageFileBytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  std::vector<uint8_t> b(bytes);
  if (!in || !in.read(reinterpret_cast<char*>(b.data()), std::streamsize(bytes)))
    Fail(path, "cannot read");
  static const uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  ImageFileHeader size;
  if (b.size() >= 8 && std::equal(kPng, kPng + 8, b.begin()))
    size = CheckPng(path, b);
  else if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF)
    size = CheckJpeg(path, b);
  else if (b.size() >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6' && std::isspace(b[2]))
    size = CheckPnm(path, b);
  else if (b.size() >= 2 && b[0] == 'B' && b[1] == 'M')
    size = CheckBmp(path, b);
  else if (b.size() >= 4 && ((b[0] == 'I' && b[1] == 'I' && b[2] == 42 && b[3] == 0) ||
                             (b[0] == 'M' && b[1] == 'M' && b[2] == 0 && b[3] == 42)))
    Fail(path, "TIFF images are not read (nothing checks them before decoding); convert to PNG");
  else if (b.size() >= 12 && std::equal(b.begin(), b.begin() + 4, "RIFF") &&
           std::equal(b.begin() + 8, b.begin() + 12, "WEBP"))
    Fail(path, "WebP images are not read (nothing checks them before decoding); convert to PNG");
  else
    Fail(path, "not a PNG, JPEG, BMP or PGM/PPM image");
  if (size.width < 1 || size.height < 1 || size.width > kMaxImageFileSide ||
      size.height > kMaxImageFileSide ||
      static_cast<long long>(size.width) * size.height > kMaxImagePixels)
    Fail(path, "image header says " + std::to_string(size.width) + "x" +
                   std::to_string(size.height) + "; images must be 1.." +
                   std::to_string(kMaxImageFileSide) + " pixels a side and at most " +
                   std::to_string(kMaxImagePixels >> 20) + " megapixels");
  return size;
}

cv::Mat ReadImageFile(const std::string& path, int imread_flags) {
  CheckImageFile(path);
  // Our one line is the message; OpenCV's own warnings would surround it.
  static const bool silenced = [] {
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    return true;
  }();
  (void)silenced;
  std::ifstream in(path, std::ios::binary);
  std::vector<uint8_t> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  cv::Mat m;
  try {
    m = cv::imdecode(b, imread_flags);
  } catch (const cv::Exception& e) {
    Fail(path, "cannot decode the image: " + e.msg);
  }
  if (m.empty()) Fail(path, "cannot decode the image (PNG/JPEG expected)");
  return m;
}

}  // namespace hndp::trainer
