// VOGUE's host-visible frame registers, LUTs and ray table. The host writes them as 32-bit
// words over TLM; at start the machine decodes them with the same table (RegisterLayout), so
// host and machine cannot disagree on the layout, and a bad word is one line naming the field.
//
// Frame registers and LUTs: what the golden bit-accurate path calls FixedFrame (its host-side
// part: LUT contents, light and view vectors, scales). Ray table: one entry per ray the host
// defines ("for each pixel a ray is defined by the host computer and sent to the
// accelerator"); the host leaves out the rays that miss the volume (their pixels stay 0).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "reference/render_params.h"
#include "rtl_models/common/register_file.h"

namespace vrw::rtl::vogue {

struct VogueFrame {
  GradientMode gradient = GradientMode::kFast;
  Projection projection = Projection::kComposite;
  bool shading = true;
  int32_t width = 0, height = 0;  // frame buffer
  int32_t num_rays = 0;           // entries in the ray table
  // LUTs (the golden's FixedFrame contents).
  std::vector<uint16_t> alpha;  // [vi << lut_grad_bits | gi]
  std::vector<uint8_t> opaque;
  std::vector<uint16_t> rgb;       // [vi*3 + c]
  std::vector<uint16_t> ks;        // [vi]
  std::vector<uint32_t> spec_pow;  // 1024 entries
  // Registers.
  int64_t grad_index_scale = 0;
  std::array<int64_t, 3> axis_scale{}, world_scale{};
  int64_t ka = 0, kd = 0;
  int32_t num_lights = 0;
  std::array<int64_t, 12> light_pos{};  // [light*3 + axis], index space, pos_frac_bits
  std::array<int64_t, 4> light_intensity{};
  bool perspective = false;
  std::array<int64_t, 3> view_vec{}, eye_pos{};
  bool depth_cue = false;
  int64_t ert = 0;
  uint64_t xray_scale = 0;
};

struct RayEntry {
  int32_t pixel = 0;                  // y * width + x
  int32_t count = 0;                  // samples (> 0)
  std::array<int64_t, 3> p0{}, dp{};  // pos_frac_bits
  int64_t cue0 = 0, dcue = 0;         // 24-bit fraction
};

// Layouts for the machine's widths (LUT sizes follow lut_value_bits and lut_grad_bits).
RegisterLayout<VogueFrame> frame_layout(const FixedPointConfig& cfg, int max_pixels);
RegisterLayout<RayEntry> ray_layout(int max_pixels, int max_count);

}  // namespace vrw::rtl::vogue
