#include "png_pixel_data.h"

#include <zlib.h>

#include <vector>

namespace hndp::trainer {
namespace {

int Channels(int colour_type) {
  switch (colour_type) {
    case 0:
      return 1;  // gray
    case 2:
      return 3;  // RGB
    case 3:
      return 1;  // palette index
    case 4:
      return 2;  // gray + alpha
    case 6:
      return 4;  // RGBA
    default:
      return 0;
  }
}

// Rows of one pass (the whole image, or one of Adam7's seven).
struct Pass {
  uint64_t rows = 0, row_bytes = 0;  // row_bytes without the filter byte
};

std::vector<Pass> Passes(const PngHeader& h) {
  const uint64_t bits = uint64_t(Channels(h.colour_type)) * h.bit_depth;
  auto pass = [&](uint64_t x0, uint64_t y0, uint64_t dx, uint64_t dy) {
    const uint64_t w = h.width > x0 ? (h.width - x0 + dx - 1) / dx : 0;
    const uint64_t r = h.height > y0 ? (h.height - y0 + dy - 1) / dy : 0;
    return w == 0 ? Pass{} : Pass{r, (w * bits + 7) / 8};
  };
  if (h.interlace == 0) return {pass(0, 0, 1, 1)};
  return {pass(0, 0, 8, 8), pass(4, 0, 8, 8), pass(0, 4, 4, 8), pass(2, 0, 4, 4),
          pass(0, 2, 2, 4), pass(1, 0, 2, 2), pass(0, 1, 1, 2)};
}

}  // namespace

std::string PngHeaderError(const PngHeader& h) {
  const int d = h.bit_depth;
  bool ok = false;
  switch (h.colour_type) {
    case 0:
      ok = d == 1 || d == 2 || d == 4 || d == 8 || d == 16;
      break;
    case 3:
      ok = d == 1 || d == 2 || d == 4 || d == 8;
      break;
    case 2:
    case 4:
    case 6:
      ok = d == 8 || d == 16;
      break;
    default:
      return "colour type " + std::to_string(h.colour_type) + " (PNG has 0, 2, 3, 4 and 6)";
  }
  if (!ok)
    return "bit depth " + std::to_string(d) + " with colour type " + std::to_string(h.colour_type);
  if (h.interlace != 0 && h.interlace != 1)
    return "interlace method " + std::to_string(h.interlace);
  return "";
}

std::string PngPixelDataError(const PngHeader& h, const uint8_t* data, std::size_t size) {
  const std::vector<Pass> passes = Passes(h);
  uint64_t expected = 0;
  for (const Pass& p : passes) expected += p.rows * (p.row_bytes + 1);
  z_stream z{};
  if (inflateInit(&z) != Z_OK) return "cannot start inflating the image data";
  z.next_in = const_cast<Bytef*>(data);
  z.avail_in = static_cast<uInt>(size);
  std::vector<uint8_t> buf(1 << 16);
  uint64_t total = 0;
  // Where the next filter byte is: pass, row within it, bytes left in the row.
  std::size_t pass = 0;
  uint64_t row = 0, left = 0;
  bool at_filter = true;
  std::string error;
  int rc = Z_OK;
  while (rc != Z_STREAM_END && error.empty()) {
    z.next_out = buf.data();
    z.avail_out = static_cast<uInt>(buf.size());
    rc = inflate(&z, Z_NO_FLUSH);
    if (rc != Z_OK && rc != Z_STREAM_END) {
      error = rc == Z_BUF_ERROR ? ""
                                : std::string("bad compressed image data (") +
                                      (z.msg ? z.msg : "zlib error") + ")";
      if (error.empty()) break;  // input used up before the stream's end
      continue;
    }
    const std::size_t got = buf.size() - z.avail_out;
    if (total + got > expected) {
      error = "more image data than its header's " + std::to_string(h.width) + "x" +
              std::to_string(h.height) + " (" + std::to_string(expected) + " bytes)";
      break;
    }
    for (std::size_t i = 0; i < got;) {
      if (at_filter) {
        while (pass < passes.size() && row >= passes[pass].rows) ++pass, row = 0;
        if (buf[i] > 4) {
          error = "bad row filter type " + std::to_string(buf[i]) + " at image data byte " +
                  std::to_string(total + i);
          break;
        }
        left = passes[pass].row_bytes;
        at_filter = false;
        ++i;
      } else {
        const uint64_t take = std::min<uint64_t>(left, got - i);
        i += take;
        left -= take;
      }
      if (!at_filter && left == 0) {
        at_filter = true;
        ++row;
      }
    }
    total += got;
    if (rc == Z_OK && z.avail_in == 0 && z.avail_out != 0) break;  // needs more than there is
  }
  inflateEnd(&z);
  if (!error.empty()) return error;
  if (total < expected)
    return "image data ends after " + std::to_string(total) + " of " + std::to_string(expected) +
           " bytes";
  return "";
}

}  // namespace hndp::trainer
