#include "reference/image.h"

#include <dlfcn.h>
#include <png.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>

#include "reference/error.h"
#include "reference/image_oiio.h"

namespace vrw {
namespace {

std::string ext_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  return path.substr(dot);
}

// Temporary sibling that keeps the extension (OIIO picks the format from it).
std::string temp_name(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  return dir + "." + base + ".tmp" + std::to_string(getpid()) + ext_of(path);
}

void commit(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw output_error(path, "cannot rename the temporary file into place");
  }
}

// OpenImageIO, loaded on first use (image_oiio.h says why). VRW_OIIO_MODULE overrides where.
struct OiioModule {
  vrw_oiio_write_fn write = nullptr;
  vrw_oiio_read_fn read = nullptr;
  vrw_oiio_compare_fn compare = nullptr;
};
const OiioModule& oiio() {
  static const OiioModule m = [] {
    const char* env = std::getenv("VRW_OIIO_MODULE");
    const std::string path = env && *env ? env : VRW_OIIO_MODULE_PATH;
    void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) throw Error(kExitInternal, "cannot load the OpenImageIO module " + path + ": " + dlerror());
    OiioModule o;
    o.write = reinterpret_cast<vrw_oiio_write_fn>(dlsym(h, "vrw_oiio_write"));
    o.read = reinterpret_cast<vrw_oiio_read_fn>(dlsym(h, "vrw_oiio_read"));
    o.compare = reinterpret_cast<vrw_oiio_compare_fn>(dlsym(h, "vrw_oiio_compare"));
    if (!o.write || !o.read || !o.compare) throw Error(kExitInternal, path + " is not the vrw OpenImageIO module");
    return o;
  }();
  return m;
}

bool is_png(const std::string& path) {
  std::string ext = ext_of(path);
  for (auto& ch : ext) ch = char(std::tolower(ch));
  return ext == ".png";
}

}  // namespace

void check_writable(const std::string& path) {
  const std::string tmp = temp_name(path);
  std::ofstream f(tmp, std::ios::binary);
  if (!f) throw output_error(path, "cannot write here (missing directory or no permission)");
  f.close();
  std::remove(tmp.c_str());
}

void write_text_file(const std::string& path, const std::string& text) {
  const std::string tmp = temp_name(path);
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw output_error(path, "cannot write here (missing directory or no permission)");
    f << text;
    f.flush();
    if (!f) {
      f.close();
      std::remove(tmp.c_str());
      throw output_error(path, "write failed");
    }
  }
  commit(tmp, path);
}

void write_image(const Image& img, const std::string& path) {
  std::string ext = ext_of(path);
  for (auto& ch : ext) ch = char(std::tolower(ch));
  const std::string tmp = temp_name(path);
  if (ext == ".png") {
    // 8-bit RGB through libpng's simplified API.
    std::vector<png_byte> px(size_t(img.width) * img.height * 3);
    for (size_t i = 0, n = size_t(img.width) * img.height; i < n; ++i)
      for (int c = 0; c < 3; ++c) px[i * 3 + c] = to_u8(img.rgba[i * 4 + c]);
    png_image im;
    std::memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    im.width = png_uint_32(img.width);
    im.height = png_uint_32(img.height);
    im.format = PNG_FORMAT_RGB;
    if (!png_image_write_to_file(&im, tmp.c_str(), 0, px.data(), 0, nullptr)) {
      std::remove(tmp.c_str());
      throw output_error(path, std::string("cannot write the PNG (") + im.message + ")");
    }
  } else {
    const bool is_float = ext == ".exr" || ext == ".hdr" || ext == ".tif" || ext == ".tiff";
    char err[512] = "";
    if (oiio().write(path.c_str(), tmp.c_str(), img.width, img.height, is_float, img.rgba.data(), err, sizeof err)) {
      std::remove(tmp.c_str());
      throw output_error(path, err);
    }
  }
  commit(tmp, path);
}

Image read_image(const std::string& path) {
  if (!is_png(path)) {
    char err[512] = "";
    int w = 0, h = 0;
    float* px = nullptr;
    if (oiio().read(path.c_str(), &w, &h, &px, err, sizeof err)) throw input_error(path, err);
    Image img(w, h);
    std::memcpy(img.rgba.data(), px, img.rgba.size() * sizeof(float));
    std::free(px);
    return img;
  }
  png_image im;
  std::memset(&im, 0, sizeof im);
  im.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&im, path.c_str()))
    throw input_error(path, std::string("cannot read image: ") + im.message);
  // 16-bit files are read as they are (linear), 8-bit ones as their 8-bit values, as OIIO does;
  // colour comes back premultiplied, as OIIO's associated-alpha default gives (libpng's
  // linear formats are premultiplied already, its 8-bit ones are not).
  const bool wide = (im.format & PNG_FORMAT_FLAG_LINEAR) != 0;
  im.format = wide ? PNG_FORMAT_LINEAR_RGB_ALPHA : PNG_FORMAT_RGBA;
  std::vector<png_byte> buf(PNG_IMAGE_SIZE(im));
  if (!png_image_finish_read(&im, nullptr, buf.data(), 0, nullptr)) {
    png_image_free(&im);
    throw input_error(path, std::string("cannot decode image: ") + im.message);
  }
  Image img(int(im.width), int(im.height));
  const auto* w16 = reinterpret_cast<const uint16_t*>(buf.data());
  for (size_t i = 0, n = size_t(img.width) * img.height; i < n; ++i) {
    float v[4];
    for (int c = 0; c < 4; ++c) v[c] = wide ? w16[i * 4 + c] / 65535.0f : buf[i * 4 + c] / 255.0f;
    for (int c = 0; c < 3; ++c) img.rgba[i * 4 + c] = v[c] * (wide ? 1.0f : v[3]);
    img.rgba[i * 4 + 3] = v[3];
  }
  return img;
}

CompareResult compare_images(const Image& a, const Image& b, double threshold) {
  if (a.width != b.width || a.height != b.height)
    throw Error(kExitInput, "image sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) + " vs " +
                                std::to_string(b.width) + "x" + std::to_string(b.height));
  CompareResult out;
  double rms = 0;
  oiio().compare(a.width, a.height, a.rgba.data(), b.rgba.data(), threshold, &out.max_error, &out.mean_error, &rms,
                 &out.differing_pixels);
  out.pixels = (long long)a.width * a.height;
  out.psnr = rms > 0 ? 20.0 * std::log10(1.0 / rms) : std::numeric_limits<double>::infinity();
  return out;
}

}  // namespace vrw
