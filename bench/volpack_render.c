/* One frame of an 8-bit raw volume through VolPack (Lacroute's shear-warp library, Debian's
 * libvolpack1-dev), the peer `vrw hybrid` is timed against by bench/compare_volpack.sh.
 * Written for this project against VolPack's documented API; nothing of VolPack is copied.
 *
 *   volpack_render RAW NX NY NZ SIZE AZIMUTH ELEVATION MODE REPEAT OUT.pgm
 *     MODE raw:        vpRenderRawVolume, classifying every frame as vrw does
 *          octree:     the same with a min-max octree (built once, timed apart)
 *          classified: vpClassifyVolume once (timed apart), then vpRenderClassifiedVolume
 *
 * The frame matches `vrw hybrid --tf ramp --no-shading --color 0:1:1:1,255:1:1:1`: opacity 0
 * up to 15 % of the range, then a linear ramp to 0.6 (the "ramp" preset), no gradient term,
 * white unshaded colour (the shade table is all ones), early termination at 0.99, orthographic,
 * the volume's diagonal across the image, vrw's (vtkCamera's) azimuth and elevation. Prints one
 * JSON line: the best frame time over REPEAT frames and the one-off preprocessing times.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <volpack.h>

typedef struct {
  short normal; /* encoded normal (vpVolumeNormals), the shading index */
  unsigned char density;
  unsigned char gradient;
} Voxel;

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void check(vpContext* vpc, vpResult r, const char* what) {
  if (r != VP_OK) {
    fprintf(stderr, "volpack_render: %s: %s\n", what, vpGetErrorString(vpGetError(vpc)));
    exit(1);
  }
}

int main(int argc, char** argv) {
  if (argc != 11) {
    fprintf(stderr, "usage: volpack_render RAW NX NY NZ SIZE AZIMUTH ELEVATION raw|octree|classified REPEAT OUT.pgm\n");
    return 2;
  }
  const int nx = atoi(argv[2]), ny = atoi(argv[3]), nz = atoi(argv[4]), size = atoi(argv[5]);
  const double az = atof(argv[6]), el = atof(argv[7]);
  const char* mode = argv[8];
  const int repeat = atoi(argv[9]);
  if (nx < 2 || ny < 2 || nz < 2 || size < 1 || size > 8192 || repeat < 1 ||
      (strcmp(mode, "raw") && strcmp(mode, "octree") && strcmp(mode, "classified"))) {
    fprintf(stderr, "volpack_render: bad arguments\n");
    return 2;
  }
  const size_t count = (size_t)nx * ny * nz;
  unsigned char* density = malloc(count);
  Voxel* vox = malloc(count * sizeof(Voxel));
  unsigned char* image = malloc((size_t)size * size);
  FILE* f = fopen(argv[1], "rb");
  if (!density || !vox || !image || !f || fread(density, 1, count, f) != count) {
    fprintf(stderr, "volpack_render: cannot read %zu voxels from %s\n", count, argv[1]);
    return 1;
  }
  fclose(f);

  vpContext* vpc = vpCreateContext();
  check(vpc, vpSetVolumeSize(vpc, nx, ny, nz), "volume size");
  check(vpc, vpSetVoxelSize(vpc, sizeof(Voxel), 3, 1, 1), "voxel size");
  check(vpc, vpSetVoxelField(vpc, 0, sizeof(short), offsetof(Voxel, normal), VP_NORM_MAX), "normal field");
  check(vpc, vpSetVoxelField(vpc, 1, sizeof(unsigned char), offsetof(Voxel, density), 255), "density field");
  check(vpc, vpSetVoxelField(vpc, 2, sizeof(unsigned char), offsetof(Voxel, gradient), VP_GRAD_MAX), "gradient field");
  check(vpc,
        vpSetRawVoxels(vpc, vox, count * sizeof(Voxel), sizeof(Voxel), nx * sizeof(Voxel),
                       (size_t)nx * ny * sizeof(Voxel)),
        "raw voxels");
  double t0 = now();
  check(vpc, vpVolumeNormals(vpc, density, count, 1, 2, 0), "normals");
  const double normals_s = now() - t0;

  /* The "ramp" preset over the density: 0 up to 0.15 * 255, then linear to 0.6 at 255. */
  static float opacity[256];
  for (int v = 0; v < 256; ++v) {
    const double x = v / 255.0;
    opacity[v] = x <= 0.15 ? 0.0f : (float)(0.6 * (x - 0.15) / 0.85);
  }
  check(vpc, vpSetClassifierTable(vpc, 0, 1, opacity, sizeof(opacity)), "classifier");
  check(vpc, vpSetd(vpc, VP_MIN_VOXEL_OPACITY, 1e-4), "min voxel opacity");
  check(vpc, vpSetd(vpc, VP_MAX_RAY_OPACITY, 0.99), "max ray opacity");
  static float shade[VP_NORM_MAX + 1];
  for (int i = 0; i <= VP_NORM_MAX; ++i) shade[i] = 255.0f; /* unshaded white (the table is in image units) */
  check(vpc, vpSetLookupShader(vpc, 1, 1, 0, shade, sizeof(shade), 0, NULL, 0), "shader");

  /* vrw's camera: at 0/0 it looks along -z with +y up (VolPack's default view); azimuth turns
     the camera about +y toward +x, elevation raises it. VolPack rotates the volume, so the
     rotations are the camera's inverse. The volume's longest side spans [-0.5, 0.5]; vrw puts
     the diagonal of the extent across the image. */
  const int longest = nx > ny ? (nx > nz ? nx : nz) : (ny > nz ? ny : nz);
  const double ex = (nx - 1.0) / (longest - 1.0), ey = (ny - 1.0) / (longest - 1.0), ez = (nz - 1.0) / (longest - 1.0);
  const double half = 0.5 * sqrt(ex * ex + ey * ey + ez * ez);
  check(vpc, vpCurrentMatrix(vpc, VP_MODEL), "model matrix");
  check(vpc, vpIdentityMatrix(vpc), "identity");
  check(vpc, vpSeti(vpc, VP_CONCAT_MODE, VP_CONCAT_LEFT), "concat mode");
  check(vpc, vpRotate(vpc, VP_Y_AXIS, az), "azimuth");
  check(vpc, vpRotate(vpc, VP_X_AXIS, -el), "elevation");
  check(vpc, vpCurrentMatrix(vpc, VP_PROJECT), "projection matrix");
  check(vpc, vpIdentityMatrix(vpc), "identity");
  check(vpc, vpWindow(vpc, VP_PARALLEL, -half, half, -half, half, -half, half), "window");
  check(vpc, vpCurrentMatrix(vpc, VP_MODEL), "model matrix");
  check(vpc, vpSetImage(vpc, image, size, size, size, VP_LUMINANCE), "image");

  double prep_s = 0;
  if (!strcmp(mode, "octree")) {
    t0 = now();
    check(vpc, vpMinMaxOctreeThreshold(vpc, 0, 4), "octree threshold");
    check(vpc, vpCreateMinMaxOctree(vpc, 0, 4), "octree");
    prep_s = now() - t0;
  } else if (!strcmp(mode, "classified")) {
    t0 = now();
    check(vpc, vpClassifyVolume(vpc), "classify");
    prep_s = now() - t0;
  }
  double best = 1e30;
  for (int r = 0; r < repeat; ++r) {
    t0 = now();
    if (!strcmp(mode, "classified"))
      check(vpc, vpRenderClassifiedVolume(vpc), "render");
    else
      check(vpc, vpRenderRawVolume(vpc), "render");
    const double s = now() - t0;
    if (s < best) best = s;
  }
  /* VolPack's image row 0 is the bottom one; a PGM's is the top. */
  FILE* o = fopen(argv[10], "wb");
  if (!o) {
    fprintf(stderr, "volpack_render: cannot write %s\n", argv[10]);
    return 1;
  }
  fprintf(o, "P5\n%d %d\n255\n", size, size);
  for (int y = size - 1; y >= 0; --y) fwrite(image + (size_t)y * size, 1, (size_t)size, o);
  fclose(o);
  printf("{\"mode\": \"%s\", \"seconds\": %.6f, \"normals_seconds\": %.6f, \"preprocess_seconds\": %.6f}\n", mode, best,
         normals_s, prep_s);
  vpDestroyContext(vpc);
  free(density), free(vox), free(image);
  return 0;
}
