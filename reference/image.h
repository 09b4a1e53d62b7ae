// Images: linear float RGBA, premultiplied (colour over black). PNG (8-bit RGB,
// for viewing) through libpng; EXR (float data), other formats and comparison
// through OpenImageIO, loaded on first use (image_oiio.h).
#pragma once
#include <memory>
#include <new>
#include <string>
#include <utility>
#include <vector>

namespace vrw {

// std::allocator, but an element made without a value is default-initialised (a float is left
// as it is) where std::allocator value-initialises it (zeroes it): a vector sized without a
// value then skips the zeroing pass. Copies and explicit values are as with std::allocator.
template <typename T>
struct DefaultInitAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  DefaultInitAllocator() = default;
  template <typename U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
};

struct Image {
  int width = 0, height = 0;
  std::vector<float, DefaultInitAllocator<float>> rgba;  // 4 floats per pixel, row-major, row 0 at the top
  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(size_t(w) * h * 4, 0.0f) {}
  // Pixels left unset, for a renderer that writes every one of them itself, in its own threads:
  // zeroing a 1024^2 image first took 5 ms of a frame, in the calling thread alone.
  struct Unset {};
  Image(int w, int h, Unset) : width(w), height(h), rgba(size_t(w) * h * 4) {}
  float* px(int x, int y) { return &rgba[(size_t(y) * width + x) * 4]; }
  const float* px(int x, int y) const { return &rgba[(size_t(y) * width + x) * 4]; }
};

// Writes by extension (.png: 8-bit RGB, .exr: float RGBA, anything else OIIO
// knows). Writes to a temporary name beside `path` and renames, so a failure
// never leaves a half-written file. Throws output_error.
void write_image(const Image& img, const std::string& path);
Image read_image(const std::string& path);  // throws input_error

// Write text atomically (temporary + rename). Throws output_error.
void write_text_file(const std::string& path, const std::string& text);
// Fail early (before a long render) if `path` cannot be created.
void check_writable(const std::string& path);

struct CompareResult {
  double psnr = 0;       // dB over RGB in [0,1]; +inf when identical
  double max_error = 0;  // largest channel difference
  double mean_error = 0;
  long long differing_pixels = 0;  // pixels with any channel differing by more than `threshold`
  long long pixels = 0;
};
// Compares RGB channels with OpenImageIO. Throws input_error on a size mismatch.
CompareResult compare_images(const Image& a, const Image& b, double threshold = 0.0);

// 8-bit quantisation used for PNG output (round to nearest, clamp).
inline unsigned char to_u8(float v) {
  const float c = v < 0 ? 0 : (v > 1 ? 1 : v);
  return static_cast<unsigned char>(c * 255.0f + 0.5f);
}

}  // namespace vrw
