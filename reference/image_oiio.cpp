#include "reference/image_oiio.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {
int fail(char* err, int n, const std::string& msg) {
  std::snprintf(err, size_t(n), "%s", msg.c_str());
  return 1;
}
OIIO::ImageBuf rgb_buf(int w, int h, const float* rgba) {
  OIIO::ImageBuf buf(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT));
  std::vector<float> rgb(size_t(w) * h * 3);
  for (size_t i = 0, n = size_t(w) * h; i < n; ++i)
    for (int c = 0; c < 3; ++c) rgb[i * 3 + c] = rgba[i * 4 + c];
  buf.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, rgb.data());
  return buf;
}
}  // namespace

extern "C" int vrw_oiio_write(const char* path, const char* tmp, int w, int h, int is_float, const float* rgba,
                              char* err, int n) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) return fail(err, n, "no image writer for this file extension (use .png or .exr)");
  const int channels = is_float ? 4 : 3;
  OIIO::ImageSpec spec(w, h, channels, is_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
  // OpenImageIO stamps the time of writing into an EXR (capDate): a fixed one, so the same render
  // gives the same file (tests/determinism/).
  spec.attribute("DateTime", "1970:01:01 00:00:00");
  if (!out->open(tmp, spec)) return fail(err, n, "cannot write here (missing directory or no permission)");
  bool ok;
  if (is_float) {
    ok = out->write_image(OIIO::TypeDesc::FLOAT, rgba);
  } else {
    std::vector<unsigned char> px(size_t(w) * h * 3);
    for (size_t i = 0, m = size_t(w) * h; i < m; ++i)
      for (int c = 0; c < 3; ++c) {
        const float v = rgba[i * 4 + c], cl = v < 0 ? 0 : (v > 1 ? 1 : v);
        px[i * 3 + c] = static_cast<unsigned char>(cl * 255.0f + 0.5f);
      }
    ok = out->write_image(OIIO::TypeDesc::UINT8, px.data());
  }
  ok = out->close() && ok;
  return ok ? 0 : fail(err, n, "image write failed");
}

extern "C" int vrw_oiio_read(const char* path, int* w, int* h, float** rgba, char* err, int n) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) return fail(err, n, "cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  const int nc = spec.nchannels;
  std::vector<float> tmp(size_t(spec.width) * spec.height * nc);
  if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, tmp.data()))
    return fail(err, n, "cannot decode image: " + in->geterror());
  float* out = static_cast<float*>(std::malloc(size_t(spec.width) * spec.height * 4 * sizeof(float)));
  if (!out) return fail(err, n, "out of memory");
  for (size_t i = 0, m = size_t(spec.width) * spec.height; i < m; ++i) {
    for (int c = 0; c < 3; ++c) out[i * 4 + c] = tmp[i * nc + std::min(c, nc - 1)];
    out[i * 4 + 3] = nc >= 4 ? tmp[i * nc + 3] : 1.0f;
  }
  in->close();
  *w = spec.width, *h = spec.height, *rgba = out;
  return 0;
}

extern "C" int vrw_oiio_compare(int w, int h, const float* a, const float* b, double threshold, double* max_error,
                                double* mean_error, double* rms_error, long long* nfail) {
  // OIIO counts a pixel as failing when a channel differs by more than failthresh.
  const auto r = OIIO::ImageBufAlgo::compare(rgb_buf(w, h, a), rgb_buf(w, h, b), float(threshold), float(threshold));
  *max_error = r.maxerror, *mean_error = r.meanerror, *rms_error = r.rms_error, *nfail = (long long)r.nfail;
  return 0;
}
