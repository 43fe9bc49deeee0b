// The pixel data of a PNG checked on its bytes before libpng sees it
// (docs/FORMATS.md "Bad input"): libpng prints its own "libpng error: ..."
// and "libpng warning: IDAT: Too much image data" lines around ours, and
// decodes some damaged files without a word.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace hndp::trainer {

struct PngHeader {
  uint32_t width = 0, height = 0;
  int bit_depth = 0, colour_type = 0, interlace = 0;
};

// "" when depth and colour type go together (PNG spec 11.2.2) and methods
// are the standard ones, else what is wrong ("bit depth 3 with colour type 0").
std::string PngHeaderError(const PngHeader& h);

// Inflates the concatenated IDAT bytes (`data`, `size`) into a small buffer
// and checks they hold exactly the filtered rows the header says, each row
// starting with a filter type 0..4 (Adam7 passes for an interlaced image).
// Stops at the first byte past the expected size, so a decompression bomb
// costs nothing. "" or what is wrong ("image data ends after 1536 of 3104 bytes").
std::string PngPixelDataError(const PngHeader& h, const uint8_t* data, std::size_t size);

}  // namespace hndp::trainer
