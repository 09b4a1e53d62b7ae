// The ray projection cone (RPC, Section 5.2): a binary tree of n-1 voxel
// combination units (VCUs) whose leaves are the n shaders. It takes one ray of
// leaves per clock and produces one base-plane pixel per clock, for every
// projection scheme, with a pipeline register after every tree level.
//
// Tree order (the golden hybrid's, reference/hybrid/rpc.h): heap numbering,
// node i has children 2i (front) and 2i+1 (back), leaf n+k is sample k front
// to back, level l holds nodes 2^l .. 2^(l+1)-1.
//
// VCU operations, each associative exactly (so the tree equals front-to-back
// sequential evaluation bit for bit):
//   MIP max; weighted sum +; first opaque: front child if found else back;
//   last opaque: back if found else front;
//   composite, in the optical-depth domain (Q = depth_frac_bits fraction,
//   log2 units, PSAT = (AB+1)*2^Q, E(x) = M[x mod 2^Q] >> (x >> Q) for x < PSAT
//   else 0, M[f] = round(2^AB * 2^(-f/2^Q)), a ROM of 2^Q entries):
//     up:    D(i) = sat(D(2i) + D(2i+1))                       L stages
//     down:  O(1) = 0, O(2i) = O(i), O(2i+1) = sat(O(i) + D(2i)) L stages
//     leaf:  w_k = E(O_k) - E(sat(O_k + tau_k)), term = (w_k*c + 2^(AB-1)) >> AB,
//            0 if the leaf is outside, tau = 0, or 2^AB - E(O_k) >= ERT (early
//            ray termination)                                   1 stage
//     up:    (C, A)(i) = (C, A)(2i) + (C, A)(2i+1)              L stages
// The folded tree makes the three sweeps over the same n-1 VCUs; pipelined so
// one pixel leaves per clock, the latency is 3L + 2 clocks (input and output
// registers included) for every scheme. Pixel: composite min(2^AB, (C, A));
// MIP the V-bit maximum in R, G, B and A = 2^AB if any sample was inside;
// weighted sum min(2^AB, (sum*XS) >> 32) and A = 2^AB; first/last opaque the
// colour and A = 2^AB if found, else 0.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <systemc>
#include <vector>

#include "models/cube3/rtl_models/beam_tag.h"
#include "models/cube3/rtl_models/latency.h"
#include "models/cube3/rtl_models/shader.h"
#include "rtl_models/common/clocked.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::cube3 {

enum class RpcScheme { kComposite, kMip, kFirstOpaque, kLastOpaque, kWeightedSum };

struct RpcParams {
  int n = 16;  // leaves; a power of two
  int accum_bits = 16, depth_frac_bits = 12;
  void validate(const std::string& who) const;
};

struct RpcFrame {
  RpcScheme scheme = RpcScheme::kComposite;
  int64_t ert = 0;          // AB bits
  uint64_t xray_scale = 0;  // XS, 32-bit fraction
  // Perspective: the weighted sum's scale per ray, XS = (XSREF*LEN + 2^15) >> 16 (the golden's
  // hybrid.h), from the LEN the shader sends with the ray.
  bool perspective = false;
  uint64_t xray_scale_ref = 0;  // XSREF, 32-bit fraction, per reference length
};

struct RpcStats {
  uint64_t pixels = 0, terminated = 0, cycles_active = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RpcStats, pixels, terminated, cycles_active)

class RPC : public ClockedBlock {
 public:
  sc_core::sc_in<bool> in_valid{"in_valid"};
  sc_core::sc_in<int> in_plane{"in_plane"}, in_ray{"in_ray"};
  sc_core::sc_in<LaneVec<Leaf>> in_leaf{"in_leaf"};
  sc_core::sc_in<int64_t> in_len{"in_len"};  // the ray's LEN (perspective weighted sum)
  sc_core::sc_out<bool> px_valid{"px_valid"};
  sc_core::sc_out<int> px_plane{"px_plane"}, px_ray{"px_ray"};
  sc_core::sc_out<LaneVec<int32_t>> px_rgba{"px_rgba"};

  RPC(sc_core::sc_module_name name, const RpcParams& p);
  void configure(const RpcFrame& f) { f_ = f; }
  const RpcStats& stats() const { return stats_; }
  int levels() const { return L_; }
  int vcus() const { return p_.n - 1; }
  int latency() const { return latency::rpc_latency(L_); }
  int64_t E(int64_t x) const {
    return x >= psat_ ? 0 : mant_[size_t(x & ((int64_t(1) << p_.depth_frac_bits) - 1))] >> (x >> p_.depth_frac_bits);
  }
  // Ports and the root VCU's registers.
  void trace(vrw::sc::VcdTrace& tf);

 private:
  struct Ray {
    int plane = 0, ray = 0;
    std::vector<int64_t> d, o, s[4];
    std::vector<uint8_t> f;
    bool terminated = false;
    uint64_t xs = 0;  // the ray's weighted-sum scale
  };
  void tick();
  void stage(Ray& r, int st);
  int64_t sat(int64_t x) const { return x < psat_ ? x : psat_; }
  RpcParams p_;
  RpcFrame f_;
  RpcStats stats_;
  int L_ = 0, depth_ = 0;
  int64_t psat_ = 0;
  std::vector<int64_t> mant_;
  std::vector<Ray> ring_;       // one context per ray in flight
  std::vector<int> stage_ctx_;  // pipeline registers: context index at each stage, -1 = bubble
  LaneVec<int32_t> px_;
  // Root VCU registers (traceable).
  int64_t root_depth_ = 0, root_c_[4] = {0, 0, 0, 0};
  bool root_found_ = false;
};

}  // namespace vrw::rtl::cube3
