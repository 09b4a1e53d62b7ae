#include "models/vogue/tlm/unit_model.h"

#include <tlm_utils/tlm_quantumkeeper.h>

#include <algorithm>
#include <chrono>
#include <ctime>

namespace vrw::tlmc::vogue {

using namespace vrw::rtl::vogue;

UnitModel::UnitModel(sc_core::sc_module_name name, const VogueParams& p) : sc_module(name), p_(p) {
  p_.validate(this->name());
  SC_THREAD(run);
}

void UnitModel::bind(VoluMemTarget& mem) {
  volumem.bind(mem.socket);
  pipe_ = std::make_unique<UnitPipeline>(p_, mem);
}

void UnitModel::configure(const VogueFrame& f, std::vector<RayEntry> rays) {
  if (f.num_lights > p_.colossus_units)
    throw param_error(std::string(name()) + ": " + std::to_string(f.num_lights) +
                      " lights need as many COLOSSUS units");
  f_ = f;
  rays_ = std::move(rays);
  configured_ = true;
}

void UnitModel::run() {
  if (!configured_) return;
  if (!pipe_) throw Error(kExitInternal, std::string(name()) + ": not bound to a VoluMem target");
  const auto wall0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();  // this process's CPU time: the speed on a shared machine
  const sc_core::sc_time T(1e6 / p_.clock_mhz, sc_core::SC_PS);
  fb_.assign(size_t(f_.width) * size_t(f_.height) * 4, 0);
  UnitPipeline& u = *pipe_;
  u.configure(f_, fb_);
  tlm_utils::tlm_quantumkeeper qk;
  qk.reset();
  for (size_t r = 0; r < rays_.size(); ++r) {
    const RayEntry& ray = rays_[r];
    ++stats_.rays;
    UnitPipeline::Segment s;
    s.ray = int32_t(r), s.k = 0, s.cue = ray.cue0;
    for (int a = 0; a < 3; ++a) s.P[a] = ray.p0[size_t(a)];
    u.run(ray, s, u.prev());  // the ray loads at the ASQ's last accepted access
    qk.set(T * double(u.prev()) - sc_core::sc_time_stamp());
    if (qk.need_sync()) qk.sync(), ++stats_.syncs;
  }
  const PipelineStats& ps = u.stats();
  stats_.points = ps.points, stats_.accesses = ps.accesses, stats_.terminated_rays = ps.terminated_rays;
  stats_.points_skipped = ps.points_skipped, stats_.credit_wait_cycles = ps.credit_wait_cycles;
  stats_.memory_wait_cycles = ps.memory_wait_cycles, stats_.rex_busy_cycles = ps.rex_busy_cycles;
  stats_.frame_cycles = u.busy_until();
  qk.set(T * double(stats_.frame_cycles) - sc_core::sc_time_stamp());
  qk.sync();
  stats_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  stats_.cpu_seconds = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
  done_ = true;
}

}  // namespace vrw::tlmc::vogue
