// The Cube-3 machine's frame registers and LUTs: everything the host loads
// before a frame (view templates, ABC constants, shader LUTs, RPC scheme).
// They are quasi-static: the host writes them as 32-bit words over TLM into
// the register space, and at `start` the machine decodes them into the units'
// frame configurations. The word layout is one table (register_layout) that
// depends only on n and the LUT index widths; host and machine both use it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "models/cube3/rtl_models/abc_buffer.h"
#include "models/cube3/rtl_models/ray_buffer.h"
#include "models/cube3/rtl_models/rpc.h"
#include "models/cube3/rtl_models/shader.h"
#include "models/cube3/rtl_models/template_sequencer.h"
#include "models/cube3/rtl_models/trilin.h"
#include "rtl_models/common/register_file.h"

namespace vrw::rtl::cube3 {

// Datapath widths of the model (the golden hybrid's HybridFixedConfig names).
struct Cube3Widths {
  int voxel_bits = 16, pos_frac_bits = 16, weight_bits = 8, grad_bits = 18;
  int lut_value_bits = 10, lut_grad_bits = 6, depth_frac_bits = 12, tau_bits = 24;
  int color_bits = 8, ks_bits = 8, normal_bits = 12, accum_bits = 16;
  void validate(const std::string& who) const;
};

// One frame's configuration of every unit.
struct Cube3Frame {
  SequencerFrame seq;
  RayBufferFrame rb;
  TrilinFrame trilin;
  AbcFrame abc;
  ShaderFrame shader;
  RpcFrame rpc;
  int base_width = 0, base_height = 0;  // base-plane image (pixels = rays 1..R-2 of planes b_min..b_max)
  int b_min = 0;                        // plane of base-image row 0
};

// The register file as a table (rtl_models/common/register_file.h): host and machine share it.
RegisterLayout<Cube3Frame> register_layout(int n, const Cube3Widths& w);
std::vector<uint32_t> encode_registers(const Cube3Frame& f, int n, const Cube3Widths& w);
// Throws param_error when the words do not describe a frame this machine can run.
Cube3Frame decode_registers(const std::vector<uint32_t>& words, int n, const Cube3Widths& w);
size_t register_words(int n, const Cube3Widths& w);

}  // namespace vrw::rtl::cube3
