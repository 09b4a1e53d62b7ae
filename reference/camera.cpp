#include "reference/camera.h"

#include <algorithm>
#include <cmath>

#include "reference/error.h"
#include "reference/volume.h"

namespace vrw {

void ViewParams::validate() const {
  if (!std::isfinite(azimuth) || !std::isfinite(elevation)) throw param_error("view angles must be finite");
  if (!std::isfinite(view_up.x) || !std::isfinite(view_up.y) || !std::isfinite(view_up.z) || length(view_up) < 1e-9)
    throw param_error("view-up must be a finite, non-zero vector");
  if (!std::isfinite(zoom) || zoom <= 0) throw param_error("zoom must be positive");
  if (!std::isfinite(distance) || distance <= 0.5) throw param_error("perspective distance must exceed 0.5 diagonals");
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw param_error("image size must be between 1x1 and 16384x16384");
}

Camera::Camera(const Volume& vol, const ViewParams& view) {
  view.validate();
  const Vec3 up = normalize(view.view_up);
  // Where the camera starts: +z (VTK's default position), made perpendicular to the up.
  Vec3 back = Vec3{0, 0, 1} - up * up.z;
  back = length(back) < 1e-6 ? Vec3{0, -1, 0} : normalize(back);  // up along z: from -y, ParaView's "+Y"
  // Rodrigues: v turned by `deg` about the unit axis k (right-handed). Multiples of 90
  // degrees are exact, so azimuth 90 or 180 is an exactly axis-aligned view.
  auto turn = [](Vec3 v, Vec3 k, double deg) {
    double c, s;
    const double q = deg / 90;
    if (q == std::floor(q) && std::fabs(q) < 1e9) {
      const int quarter = int(std::fmod(q, 4.0) + 4) % 4;
      c = quarter == 0 ? 1 : quarter == 2 ? -1 : 0;
      s = quarter == 1 ? 1 : quarter == 3 ? -1 : 0;
    } else {
      c = std::cos(deg * M_PI / 180);
      s = std::sin(deg * M_PI / 180);
    }
    return v * c + cross(k, v) * s + k * (dot(k, v) * (1 - c));
  };
  back = turn(back, up, view.azimuth);         // vtkCamera::Azimuth: about the view-up
  right_ = normalize(cross(-back, up));        // the image's right, unchanged by elevation
  back = turn(back, -right_, view.elevation);  // vtkCamera::Elevation: about -right
  forward_ = normalize(-back);
  down_ = cross(forward_, right_);
  // -0 components become +0, so axis-aligned views give the same reciprocal directions
  // (1/d = +inf) in every caster's slab and traversal tests.
  for (Vec3* v : {&right_, &down_, &forward_}) *v = *v + Vec3{0, 0, 0};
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
