// The OpenImageIO side of reference/image.cpp, built as its own shared module
// (libvrw_oiio.so) and loaded with dlopen only when a run needs it: EXR and the
// other formats OIIO knows, and image comparison. PNG, what nearly every run
// writes, goes through libpng, so a run does not load OIIO's ~260 libraries
// (0.6-0.9 s and 130 MiB before main).
#pragma once

extern "C" {
// Each returns 0 on success, else writes a message into err (err_size bytes).
typedef int (*vrw_oiio_write_fn)(const char* path, const char* tmp, int width, int height, int is_float,
                                 const float* rgba, char* err, int err_size);
// Reads into a malloc'd RGBA float buffer (*rgba, freed by the caller with free()).
typedef int (*vrw_oiio_read_fn)(const char* path, int* width, int* height, float** rgba, char* err, int err_size);
// Compares RGB of two RGBA float images of one size (OIIO's compare).
typedef int (*vrw_oiio_compare_fn)(int width, int height, const float* a, const float* b, double threshold,
                                   double* max_error, double* mean_error, double* rms_error, long long* nfail);
int vrw_oiio_write(const char* path, const char* tmp, int width, int height, int is_float, const float* rgba, char* err,
                   int err_size);
int vrw_oiio_read(const char* path, int* width, int* height, float** rgba, char* err, int err_size);
int vrw_oiio_compare(int width, int height, const float* a, const float* b, double threshold, double* max_error,
                     double* mean_error, double* rms_error, long long* nfail);
}
