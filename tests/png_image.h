#pragma once
// A small PNG reader for the report tests: the header, and the pixels of 8-bit grey, RGB or
// RGBA non-interlaced images (what gnuplot's pngcairo and Chromium's screenshots write),
// enough to tell a real chart or page from a blank one.
#include <zlib.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

namespace isu_test {

struct PngImage {
  bool valid = false;
  std::string error;
  std::uint32_t width = 0, height = 0;
  int channels = 0;
  std::vector<std::uint8_t> pixels;  // row-major, `channels` bytes a pixel

  // Distinct colours, and the share of pixels that differ from the most common colour.
  std::size_t distinct_colours() const {
    std::set<std::uint32_t> c;
    for (std::size_t i = 0; i + std::size_t(channels) <= pixels.size(); i += std::size_t(channels)) {
      std::uint32_t v = 0;
      for (int k = 0; k < std::min(channels, 3); ++k) v = v << 8 | pixels[i + std::size_t(k)];
      c.insert(v);
    }
    return c.size();
  }
};

inline std::uint32_t be32(const std::uint8_t* p) { return std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 | p[3]; }

inline PngImage read_png(const std::string& path) {
  PngImage img;
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> f((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const std::uint8_t sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  if (f.size() < 33 || !std::equal(sig, sig + 8, f.begin())) {
    img.error = "not a PNG (signature)";
    return img;
  }
  std::vector<std::uint8_t> idat;
  int depth = 0, colour = 0, interlace = 0;
  for (std::size_t p = 8; p + 12 <= f.size();) {
    const std::uint32_t len = be32(&f[p]);
    const std::string type(f.begin() + long(p) + 4, f.begin() + long(p) + 8);
    if (p + 12 + len > f.size()) break;
    const std::uint8_t* d = &f[p + 8];
    if (type == "IHDR") {
      img.width = be32(d);
      img.height = be32(d + 4);
      depth = d[8];
      colour = d[9];
      interlace = d[12];
    } else if (type == "IDAT") {
      idat.insert(idat.end(), d, d + len);
    } else if (type == "IEND") {
      break;
    }
    p += 12 + len;
  }
  img.channels = colour == 0 ? 1 : colour == 2 ? 3 : colour == 4 ? 2 : colour == 6 ? 4 : 0;
  if (depth != 8 || img.channels == 0 || interlace != 0) {
    img.error = "unsupported PNG (depth " + std::to_string(depth) + ", colour type " + std::to_string(colour) + ")";
    return img;
  }
  const std::size_t stride = std::size_t(img.width) * std::size_t(img.channels);
  std::vector<std::uint8_t> raw((stride + 1) * img.height);
  uLongf raw_len = uLongf(raw.size());
  if (uncompress(raw.data(), &raw_len, idat.data(), uLong(idat.size())) != Z_OK || raw_len != raw.size()) {
    img.error = "corrupt image data";
    return img;
  }
  img.pixels.assign(stride * img.height, 0);
  const std::size_t bpp = std::size_t(img.channels);
  for (std::uint32_t y = 0; y < img.height; ++y) {
    const std::uint8_t filter = raw[y * (stride + 1)];
    const std::uint8_t* src = &raw[y * (stride + 1) + 1];
    std::uint8_t* row = &img.pixels[y * stride];
    const std::uint8_t* up = y ? &img.pixels[(y - 1) * stride] : nullptr;
    for (std::size_t x = 0; x < stride; ++x) {
      const int a = x >= bpp ? row[x - bpp] : 0, b = up ? up[x] : 0, c = (up && x >= bpp) ? up[x - bpp] : 0;
      int v = src[x];
      switch (filter) {
        case 1: v += a; break;
        case 2: v += b; break;
        case 3: v += (a + b) / 2; break;
        case 4: {
          const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
          v += (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
          break;
        }
        default: break;
      }
      row[x] = std::uint8_t(v & 0xff);
    }
  }
  img.valid = true;
  return img;
}

}  // namespace isu_test
