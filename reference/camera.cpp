#include "reference/camera.h"

#include <algorithm>
#include <cmath>

#include "reference/error.h"
#include "reference/volume.h"

namespace vrw {

void ViewParams::validate() const {
  if (!std::isfinite(azimuth) || !std::isfinite(elevation)) throw param_error("view angles must be finite");
  if (!std::isfinite(zoom) || zoom <= 0) throw param_error("zoom must be positive");
  if (!std::isfinite(distance) || distance <= 0.5) throw param_error("perspective distance must exceed 0.5 diagonals");
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw param_error("image size must be between 1x1 and 16384x16384");
}

Camera::Camera(const Volume& vol, const ViewParams& view) {
  view.validate();
  const double az = view.azimuth * M_PI / 180, el = view.elevation * M_PI / 180;
  forward_ = {std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el)};
  right_ = {std::cos(az), 0, -std::sin(az)};
  down_ = cross(forward_, right_);
  setup(vol, view);
}

Camera::Camera(const Volume& vol, const ViewParams& view, Vec3 right, Vec3 down, Vec3 forward) {
  view.validate();
  auto near = [](double a, double b) { return std::fabs(a - b) < 1e-6; };
  if (!near(length(right), 1) || !near(length(down), 1) || !near(length(forward), 1) || !near(dot(right, down), 0) ||
      !near(dot(right, forward), 0) || !near(dot(down, forward), 0) || !near(dot(cross(right, down), forward), 1))
    throw param_error(
        "view matrix must be a rotation (orthonormal rows right, down, forward with right x down = forward)");
  right_ = right;
  down_ = down;
  forward_ = forward;
  setup(vol, view);
}

void Camera::setup(const Volume& vol, const ViewParams& view) {
  const auto e = vol.extent();
  centre_ = {e[0] / 2, e[1] / 2, e[2] / 2};
  diag_ = std::max(1e-9, std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]));
  width_ = view.width;
  height_ = view.height;
  perspective_ = view.perspective;
  const double span = diag_ / view.zoom;
  pixel_size_ = span / std::max(width_, height_);
  if (perspective_) {
    const double dist = view.distance * diag_;
    eye_ = centre_ - forward_ * dist;
    tan_half_ = (span / 2) / dist;
  } else {
    eye_ = centre_ - forward_ * diag_;  // image plane well in front of the volume
  }
}

Ray Camera::ray(int u, int v) const {
  const double x = (u + 0.5 - width_ / 2.0), y = (v + 0.5 - height_ / 2.0);
  if (perspective_) {
    const double s = 2.0 * tan_half_ / std::max(width_, height_);
    return {eye_, normalize(forward_ + right_ * (x * s) + down_ * (y * s))};
  }
  return {eye_ + right_ * (x * pixel_size_) + down_ * (y * pixel_size_), forward_};
}

}  // namespace vrw
