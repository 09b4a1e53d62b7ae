// COMET, the compositing unit (Section 4.1): "sums up the intensities of all points on a ray
// and passes the pixel color to the frame-buffer". Golden stage 9, one sample per clock:
//   composite: a = alpha << (AB - alpha_bits); w = ((2^AB - A)*a + 2^(AB-1)) >> AB;
//              C += (w*c + 2^(AB-1)) >> AB; A += w; early ray termination when A >= ERT
//   mip: max S; weighted sum: sum(S) * XS >> 32; first/last opaque: c of the first/last sample
//   whose opaque bit is set (first opaque stops the ray like ERT).
// A ray ends at its last sample or when it stops early; COMET then writes its pixel. A ray
// that stops early is reported to the ASQ (term_valid/term_ray), and the samples of it still
// in the pipeline are discarded here (counted: the cost of the feedback latency).
// `retired` counts every sample that left the pipeline (the machine's end-of-frame test).
#pragma once
#include <cstdint>
#include <string>
#include <systemc>

#include <nlohmann/json.hpp>

#include "models/vogue/rtl_models/types.h"
#include "reference/render_params.h"
#include "rtl_models/common/clocked.h"
#include "testbench/common/sc_support.h"

namespace vrw::rtl::vogue {

struct CometParams {
  int accum_bits = 16, alpha_bits = 12;
  void validate(const std::string& who) const;
};

struct CometFrame {
  Projection projection = Projection::kComposite;
  int64_t ert = 0;
  uint64_t xray_scale = 0;
};

struct CometStats {
  uint64_t samples = 0, composited = 0, pixels = 0;
  uint64_t early_terminated = 0;  // composite rays stopped by ERT
  uint64_t opaque_stops = 0;      // first-opaque rays stopped at their first opaque sample
  uint64_t discarded = 0;         // samples of stopped rays still in flight
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(CometStats, samples, composited, pixels, early_terminated, opaque_stops, discarded)

// The compositing arithmetic and ray state (the untimed core the pin-level COMET and the TLM
// unit model share).
class CometCore {
 public:
  explicit CometCore(const CometParams& p) : p_(p) {}
  void configure(const CometFrame& f);
  // One sample; true when it ends its ray (px then holds the pixel; stop: ended early, before
  // the ray's last sample, so the ASQ is told).
  bool accept(const ShadedSample& s, PixelWrite& px, bool& stop);
  CometStats stats;
  const CometParams& params() const { return p_; }
  const int64_t* accumulated_colour() const { return C_; }
  // A ray's compositing state, for several units (tlm/multi_unit.h): the unit a ray leaves
  // sends it with the ray, the next unit resumes the ray from it, so the sums continue exactly.
  struct RayState {
    int32_t ray = -1;
    int64_t C[3] = {0, 0, 0}, A = 0, smax = 0;
    uint64_t xsum = 0;
  };
  RayState ray_state() const { return {cur_ray_, {C_[0], C_[1], C_[2]}, A_, smax_, xsum_}; }
  void resume_ray(const RayState& s) {
    cur_ray_ = s.ray, finished_ = false, A_ = s.A, smax_ = s.smax, xsum_ = s.xsum;
    for (int q = 0; q < 3; ++q) C_[q] = s.C[q];
  }
  int64_t accumulated_opacity() const { return A_; }
  // True when `ray` is the current ray and has ended: its samples still arriving are discarded.
  bool ended(int32_t ray) const { return ray == cur_ray_ && finished_; }

 private:
  CometParams p_;
  CometFrame f_;
  int cur_ray_ = -1;
  bool finished_ = false;
  int64_t C_[3] = {0, 0, 0}, A_ = 0, smax_ = 0;
  uint64_t xsum_ = 0;
};

class COMET : public ClockedBlock {
 public:
  sc_core::sc_in<bool> in_valid{"in_valid"};
  sc_core::sc_in<ShadedSample> in{"in"};
  sc_core::sc_out<bool> px_valid{"px_valid"};
  sc_core::sc_out<PixelWrite> px{"px"};
  sc_core::sc_out<bool> term_valid{"term_valid"};
  sc_core::sc_out<int> term_ray{"term_ray"};
  sc_core::sc_out<uint64_t> retired{"retired"};

  COMET(sc_core::sc_module_name name, const CometParams& p);
  void configure(const CometFrame& f);
  const CometStats& stats() const { return core_.stats; }
  void trace(vrw::sc::VcdTrace& tf) const;

 private:
  void tick();
  CometCore core_;
  PixelWrite px_reg_;
};

}  // namespace vrw::rtl::vogue
