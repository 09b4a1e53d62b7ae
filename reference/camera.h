// Cameras. One convention for every caster and model (documented in README), the one
// vtkCamera and ParaView use, so the same numbers give the same picture there:
//
// World space is the volume's: voxel (i,j,k) at (i*sx, j*sy, k*sz). The view-up is +y by
// default. At azimuth = elevation = 0 the camera sits on the +z side of the volume's centre
// and looks along -z with +x to the right and +y up, so the image's top row shows the
// largest y. Azimuth turns the camera about the view-up through the centre (positive:
// toward +x, as vtkCamera::Azimuth); positive elevation then raises it about the image's
// right axis so it looks down (vtkCamera::Elevation). Another view-up tilts the whole
// frame: the camera starts on the side of +z perpendicular to the view-up (or on -y when
// the view-up is along z, as ParaView's "+Y" view), and turns about that view-up.
// Up to |elevation| < 90 this is vtkCamera's picture; beyond, the camera goes on over the
// pole (VTK, keeping its view-up, would turn the image the other way up).
//
// Internally the basis is (right, down, forward), right-handed (right x down = forward),
// so an image row index grows along `down`.
//
// Orthographic: the image spans D/zoom world units across its larger side,
// D = the diagonal of the volume's extent, so the whole volume is visible at
// any angle when zoom = 1. Perspective: the eye sits at distance `distance`*D
// from the centre and the field of view fits D/zoom at the centre.
#pragma once
#include "reference/vec.h"

namespace vrw {

struct Volume;

struct Ray {
  Vec3 origin;     // world space
  Vec3 direction;  // world space, unit length
};

struct ViewParams {
  double azimuth = 0, elevation = 0;  // degrees
  Vec3 view_up{0, 1, 0};              // world direction shown upward (any length)
  double zoom = 1.0;
  bool perspective = false;
  double distance = 2.0;  // perspective eye distance, in volume diagonals
  int width = 256, height = 256;
  void validate() const;  // throws param_error
};

class Camera {
 public:
  Camera() = default;
  // From azimuth/elevation about the volume centre.
  Camera(const Volume& vol, const ViewParams& view);
  // From an explicit basis (rows right, down, forward; must be orthonormal).
  Camera(const Volume& vol, const ViewParams& view, Vec3 right, Vec3 down, Vec3 forward);

  // Ray through the centre of pixel (u, v).
  Ray ray(int u, int v) const;
  int width() const { return width_; }
  int height() const { return height_; }
  bool perspective() const { return perspective_; }
  Vec3 right() const { return right_; }
  Vec3 down() const { return down_; }
  Vec3 forward() const { return forward_; }
  Vec3 eye() const { return eye_; }
  Vec3 centre() const { return centre_; }
  double pixel_size() const { return pixel_size_; }  // orthographic: world units per pixel
  double diagonal() const { return diag_; }

 private:
  void setup(const Volume& vol, const ViewParams& view);
  Vec3 right_{1, 0, 0}, down_{0, 1, 0}, forward_{0, 0, 1};
  Vec3 eye_, centre_;
  bool perspective_ = false;
  double pixel_size_ = 1, tan_half_ = 0.5, diag_ = 1;
  int width_ = 1, height_ = 1;
};

}  // namespace vrw
