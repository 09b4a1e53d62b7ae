#include "reference/image.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "reference/error.h"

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

OIIO::ImageBuf to_buf(const Image& img, int channels) {
  OIIO::ImageSpec spec(img.width, img.height, channels, OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf buf(spec);
  std::vector<float> tmp(size_t(img.width) * img.height * channels);
  for (size_t i = 0, n = size_t(img.width) * img.height; i < n; ++i)
    for (int c = 0; c < channels; ++c) tmp[i * channels + c] = img.rgba[i * 4 + c];
  buf.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, tmp.data());
  return buf;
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
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw output_error(path, "no image writer for this file extension (use .png or .exr)");
  const bool is_float = ext == ".exr" || ext == ".hdr" || ext == ".tif" || ext == ".tiff";
  const int channels = is_float ? 4 : 3;
  OIIO::ImageSpec spec(img.width, img.height, channels, is_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  // OpenImageIO stamps the time of writing into an EXR (capDate): a fixed one, so the same render
  // gives the same file (tests/determinism/).
  spec.attribute("DateTime", "1970:01:01 00:00:00");
  if (!out->open(tmp, spec)) {
    std::remove(tmp.c_str());
    throw output_error(path, "cannot write here (missing directory or no permission)");
  }
  bool ok;
  if (is_float) {
    ok = out->write_image(OIIO::TypeDesc::FLOAT, img.rgba.data());
  } else {
    std::vector<unsigned char> px(size_t(img.width) * img.height * 3);
    for (size_t i = 0, n = size_t(img.width) * img.height; i < n; ++i)
      for (int c = 0; c < 3; ++c) px[i * 3 + c] = to_u8(img.rgba[i * 4 + c]);
    ok = out->write_image(OIIO::TypeDesc::UINT8, px.data());
  }
  ok = out->close() && ok;
  if (!ok) {
    std::remove(tmp.c_str());
    throw output_error(path, "image write failed");
  }
  commit(tmp, path);
}

Image read_image(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw input_error(path, "cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  Image img(spec.width, spec.height);
  std::vector<float> tmp(size_t(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, tmp.data()))
    throw input_error(path, "cannot decode image: " + in->geterror());
  for (size_t i = 0, n = size_t(spec.width) * spec.height; i < n; ++i) {
    for (int c = 0; c < 3; ++c) img.rgba[i * 4 + c] = tmp[i * spec.nchannels + std::min(c, spec.nchannels - 1)];
    img.rgba[i * 4 + 3] = spec.nchannels >= 4 ? tmp[i * spec.nchannels + 3] : 1.0f;
  }
  in->close();
  return img;
}

CompareResult compare_images(const Image& a, const Image& b, double threshold) {
  if (a.width != b.width || a.height != b.height)
    throw Error(kExitInput, "image sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) + " vs " +
                                std::to_string(b.width) + "x" + std::to_string(b.height));
  OIIO::ImageBuf A = to_buf(a, 3), B = to_buf(b, 3);
  // OIIO counts a pixel as failing when a channel differs by more than failthresh.
  const auto r = OIIO::ImageBufAlgo::compare(A, B, float(threshold), float(threshold));
  CompareResult out;
  out.pixels = (long long)a.width * a.height;
  out.max_error = r.maxerror;
  out.mean_error = r.meanerror;
  out.differing_pixels = (long long)r.nfail;
  out.psnr = r.rms_error > 0 ? 20.0 * std::log10(1.0 / r.rms_error) : std::numeric_limits<double>::infinity();
  return out;
}

}  // namespace vrw
