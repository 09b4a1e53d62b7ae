#include "models/vogue/tlm/multi_unit.h"

#include <tlm_utils/tlm_quantumkeeper.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <queue>

#include "rtl_models/common/params.h"

namespace vrw::tlmc::vogue {

using namespace vrw::rtl::vogue;

const char* to_string(Interconnect i) { return i == Interconnect::kBus ? "bus" : "ring"; }

Interconnect interconnect_from_string(const std::string& s) {
  if (s == "bus") return Interconnect::kBus;
  if (s == "ring") return Interconnect::kRing;
  throw param_error("vogue interconnect: '" + s + "' must be bus or ring");
}

void MultiUnitParams::validate(const std::string& who) const {
  if (units != 1 && units != 8 && units != 64)
    throw param_error(who + ": units " + std::to_string(units) + " must be 1, 8 (2x2x2) or 64 (4x4x4)");
  // The paper: "A multi-master bus can be used for up to eight engines"; the ring network is 4x4x4.
  if (interconnect == Interconnect::kBus && units > 8)
    throw param_error(who + ": the multi-master bus serves up to 8 units, not " + std::to_string(units) +
                      " (use --interconnect ring)");
  if (interconnect == Interconnect::kRing && units != 64)
    throw param_error(who + ": the ring-connected cubic network is 4x4x4 (64 units), not " + std::to_string(units));
  if (!(link_mbps > 0) || !std::isfinite(link_mbps))
    throw param_error(who + ": link bandwidth " + std::to_string(link_mbps) + " MB/s must be > 0");
  if (!(link_latency_ns >= 0) || !std::isfinite(link_latency_ns))
    throw param_error(who + ": link latency " + std::to_string(link_latency_ns) + " ns must be >= 0");
}

// Per unit: the unit pipeline (the single unit model's timing and datapath, its own VoluMem and
// COMET), its own rays and the hand-offs that have reached it.
struct MultiUnitModel::Unit {
  std::unique_ptr<UnitPipeline> pipe;
  UnitPipeline::Box box;
  size_t next_ray = 0;      // next ray of its own (host's table) not yet started
  std::vector<size_t> own;  // its own rays (first point in its subvolume), raster order
  struct Job {
    uint64_t ready;
    UnitPipeline::Segment seg;
    CometCore::RayState comet;
    uint64_t seq;
    bool operator>(const Job& o) const { return ready != o.ready ? ready > o.ready : seq > o.seq; }
  };
  std::priority_queue<Job, std::vector<Job>, std::greater<Job>> inbox;
};

MultiUnitModel::~MultiUnitModel() { msg_.clear_extension(&msg_stamp_); }  // a member, not the payload's to delete

MultiUnitModel::MultiUnitModel(sc_core::sc_module_name name, const VogueParams& up, const MultiUnitParams& mp)
    : sc_module(name), up_(up), mp_(mp) {
  mp_.validate(this->name());
  up_.validate(this->name());
  g_ = mp_.grid();
  dims_ = up_.memory.dims;
  const int U = mp_.units;
  lo_.resize(size_t(U)), hi_.resize(size_t(U));
  for (int u = 0; u < U; ++u) {
    const int c[3] = {u % g_, (u / g_) % g_, u / (g_ * g_)};
    VoluMemParams vp = up_.memory;
    for (int a = 0; a < 3; ++a) {
      lo_[size_t(u)][size_t(a)] = int(int64_t(c[a]) * dims_[size_t(a)] / g_);
      hi_[size_t(u)][size_t(a)] = int(int64_t(c[a] + 1) * dims_[size_t(a)] / g_);
      vp.dims[size_t(a)] = hi_[size_t(u)][size_t(a)] - lo_[size_t(u)][size_t(a)] + 3;  // [lo-1, hi+2)
    }
    mems_.push_back(std::make_unique<VoluMemTarget>(("volumem" + std::to_string(u)).c_str(), vp, up_.clock_mhz));
    mem_sockets_.push_back(std::make_unique<tlm_utils::simple_initiator_socket<MultiUnitModel>>(
        ("volumem_port" + std::to_string(u)).c_str()));
    mem_sockets_.back()->bind(mems_.back()->socket);
    auto un = std::make_unique<Unit>();
    const std::array<int, 3> origin{lo_[size_t(u)][0] - 1, lo_[size_t(u)][1] - 1, lo_[size_t(u)][2] - 1};
    un->pipe = std::make_unique<UnitPipeline>(up_, *mems_.back(), origin);  // its VoluMem holds [lo-1, hi+2)
    un->box.lo = lo_[size_t(u)], un->box.hi = hi_[size_t(u)], un->box.dims = dims_;
    units_.push_back(std::move(un));
  }
  ResourceParams rp;
  rp.clock_mhz = mp_.link_mbps;  // one byte per link clock
  rp.bytes_per_cycle = 1;
  rp.latency = unsigned(std::ceil(mp_.link_latency_ns * mp_.link_mbps / 1000.0 - 1e-9));
  const size_t nlinks = mp_.interconnect == Interconnect::kBus ? 1 : 192;
  net_ = std::make_unique<ResourceTarget>(mp_.interconnect == Interconnect::kBus ? "bus" : "ring_network", rp, nlinks,
                                          [](uint64_t a) { return size_t(a); });
  network.bind(net_->socket);
  link_msgs_.assign(nlinks, 0);
  msg_.set_extension(&msg_stamp_);  // the one hand-off payload, reused (released in the destructor)
  SC_THREAD(run);
}

std::string MultiUnitModel::link_name(size_t l) const {
  if (mp_.interconnect == Interconnect::kBus) return "bus";
  const char* ax = "xyz";
  const size_t a = l / 64, r = (l % 64) / 4, i = l % 4;
  return std::string(1, ax[a]) + "-ring" + std::to_string(r) + ":" + std::to_string(i) + "-" +
         std::to_string((i + 1) % 4);
}

void MultiUnitModel::load(const Volume& vol) {
  const int nx = dims_[0], ny = dims_[1], nz = dims_[2];
  if (vol.dims != dims_) throw param_error(std::string(name()) + ": volume dims differ from the units' dataset");
  for (size_t u = 0; u < mems_.size(); ++u) {
    const auto& lo = lo_[u];
    const int lx = hi_[u][0] - lo[0] + 3, ly = hi_[u][1] - lo[1] + 3, lz = hi_[u][2] - lo[2] + 3;
    std::vector<uint16_t> row(static_cast<size_t>(lx));
    for (int z = 0; z < lz; ++z)
      for (int y = 0; y < ly; ++y) {
        const int gy = lo[1] - 1 + y, gz = lo[2] - 1 + z;
        for (int x = 0; x < lx; ++x) {
          const int gx = lo[0] - 1 + x;
          const bool in = gx >= 0 && gy >= 0 && gz >= 0 && gx < nx && gy < ny && gz < nz;
          row[size_t(x)] = in ? vol.at(gx, gy, gz) : uint16_t(0);
        }
        tlm::tlm_generic_payload tx;
        tx.set_command(tlm::TLM_WRITE_COMMAND);
        tx.set_address(kVoxels + 2ull * uint64_t(lx) * (uint64_t(y) + uint64_t(ly) * uint64_t(z)));
        tx.set_data_ptr(reinterpret_cast<unsigned char*>(row.data()));
        tx.set_data_length(unsigned(row.size() * 2));
        tx.set_streaming_width(unsigned(row.size() * 2));
        sc_core::sc_time d = sc_core::SC_ZERO_TIME;
        (*mem_sockets_[u])->b_transport(tx, d);
        if (tx.is_response_error()) throw Error(kExitInternal, std::string(name()) + ": subvolume load failed");
      }
  }
}

void MultiUnitModel::configure(const VogueFrame& f, std::vector<RayEntry> rays) {
  if (f.num_lights > up_.colossus_units)
    throw param_error(std::string(name()) + ": " + std::to_string(f.num_lights) +
                      " lights need as many COLOSSUS units");
  f_ = f;
  rays_ = std::move(rays);
  configured_ = true;
}

int MultiUnitModel::owner(const int base[3]) const {
  int c[3];
  for (int a = 0; a < 3; ++a) {
    const int n = dims_[size_t(a)];
    const int b = std::clamp(base[a], 0, n - 1);
    c[a] = int((int64_t(b) * g_ + g_ - 1) / n);  // candidate, then fix up against the integer bounds
    c[a] = std::clamp(c[a], 0, g_ - 1);
    while (c[a] > 0 && b < int(int64_t(c[a]) * n / g_)) --c[a];
    while (c[a] < g_ - 1 && b >= int(int64_t(c[a] + 1) * n / g_)) ++c[a];
  }
  return c[0] + g_ * (c[1] + g_ * c[2]);
}

// One message from unit `from` to unit `to`, ready at unit edge `ready`: on the bus one
// transaction; on the ring one transaction per link of its route, each link taken when the
// previous hop has delivered. Returns the unit edge it has arrived at.
int64_t MultiUnitModel::send(int from, int to, uint64_t ready) {
  const double r = mp_.link_mbps / up_.clock_mhz;              // link clocks per unit clock
  uint64_t t = uint64_t(std::ceil(double(ready) * r - 1e-9));  // link clocks
  tlm::tlm_generic_payload& tx = msg_;
  CycleStamp* st = &msg_stamp_;
  unsigned char msg[kHandOffBytes] = {};
  auto hop = [&](size_t link) {
    st->ready = t;
    tx.set_command(tlm::TLM_WRITE_COMMAND);
    tx.set_address(link);
    tx.set_data_ptr(msg);
    tx.set_data_length(kHandOffBytes);
    tx.set_streaming_width(kHandOffBytes);
    tx.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    sc_core::sc_time d = sc_core::SC_ZERO_TIME;
    network->b_transport(tx, d);
    if (tx.is_response_error()) throw Error(kExitInternal, std::string(name()) + ": network transaction failed");
    stats_.network_wait_link_cycles += st->start - t;
    t = st->end;
    ++link_msgs_[link];
    ++stats_.hops;
  };
  if (mp_.interconnect == Interconnect::kBus) {
    hop(0);
  } else {
    int c[3] = {from % 4, (from / 4) % 4, from / 16};
    const int d[3] = {to % 4, (to / 4) % 4, to / 16};
    for (int a = 0; a < 3; ++a)
      while (c[a] != d[a]) {
        const int fwd = (d[a] - c[a] + 4) % 4;  // hops the positive way round the ring
        const int o1 = c[(a + 1) % 3], o2 = c[(a + 2) % 3];
        const size_t ring = size_t(a) * 64 + size_t(o1 + 4 * o2) * 4;
        if (fwd <= 2)
          hop(ring + size_t(c[a])), c[a] = (c[a] + 1) % 4;
        else
          hop(ring + size_t((c[a] + 3) % 4)), c[a] = (c[a] + 3) % 4;
      }
  }
  ++stats_.handoffs;
  stats_.handoff_bytes += kHandOffBytes;
  return int64_t(std::ceil(double(t) / r - 1e-9));
}

void MultiUnitModel::run() {
  if (!configured_) return;
  const auto wall0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();  // this process's CPU time: the speed on a shared machine
  const int F = up_.widths.pos_frac_bits, U = mp_.units;
  const sc_core::sc_time T(1e6 / up_.clock_mhz, sc_core::SC_PS);
  fb_.assign(size_t(f_.width) * size_t(f_.height) * 4, 0);
  for (auto& un : units_) un->pipe->configure(f_, fb_), un->next_ray = 0, un->own.clear();
  for (size_t r = 0; r < rays_.size(); ++r) {
    int base[3];
    for (int a = 0; a < 3; ++a) base[a] = int(rays_[r].p0[size_t(a)] >> F);
    units_[size_t(owner(base))]->own.push_back(r);
  }
  stats_.unit_points.assign(size_t(U), 0);
  stats_.unit_busy_until.assign(size_t(U), 0);
  uint64_t seq = 0, frame_end = 0;
  tlm_utils::tlm_quantumkeeper qk;
  qk.reset();

  for (;;) {
    // The unit whose next segment starts earliest: an arrived hand-off first, else its own
    // next ray, else (idle) the next hand-off to arrive.
    int best = -1;
    uint64_t best_t = ~uint64_t(0);
    bool best_inbox = false;
    for (int u = 0; u < U; ++u) {
      Unit& un = *units_[size_t(u)];
      const uint64_t prev = un.pipe->prev();
      uint64_t t;
      bool ib;
      if (!un.inbox.empty() && un.inbox.top().ready <= prev)
        t = prev, ib = true;
      else if (un.next_ray < un.own.size())
        t = prev, ib = false;
      else if (!un.inbox.empty())
        t = un.inbox.top().ready, ib = true;
      else
        continue;
      if (t < best_t) best_t = t, best = u, best_inbox = ib;
    }
    if (best < 0) break;
    Unit& un = *units_[size_t(best)];
    UnitPipeline& pipe = *un.pipe;
    Unit::Job job;
    if (best_inbox) {
      job = un.inbox.top();
      un.inbox.pop();
      pipe.comet().resume_ray(job.comet);
      if (job.ready > pipe.prev()) stats_.idle_cycles += job.ready - pipe.prev();
    } else {
      const size_t r = un.own[un.next_ray++];
      job.ready = 0, job.seq = 0;
      job.seg.ray = int32_t(r), job.seg.k = 0, job.seg.cue = rays_[r].cue0;
      for (int a = 0; a < 3; ++a) job.seg.P[a] = rays_[r].p0[size_t(a)];
      ++stats_.rays;
    }
    ++stats_.segments;
    const RayEntry& ray = rays_[size_t(job.seg.ray)];
    const uint64_t points0 = pipe.stats().points;
    int base[3];
    UnitPipeline::Segment seg = job.seg;
    const UnitPipeline::End end = pipe.run(ray, seg, std::max(pipe.prev(), job.ready), U > 1 ? &un.box : nullptr, base);
    stats_.unit_points[size_t(best)] += pipe.stats().points - points0;
    if (end == UnitPipeline::End::kLeft) {
      // The state leaves once the segment's last sample is through COMET.
      const int next_owner = owner(base);
      Unit::Job h;
      h.seg = seg, h.comet = pipe.comet().ray_state(), h.seq = ++seq;
      h.ready = uint64_t(send(best, next_owner, pipe.segment_comet() + 1));
      units_[size_t(next_owner)]->inbox.push(h);
    }
    frame_end = std::max(frame_end, pipe.busy_until());
    stats_.unit_busy_until[size_t(best)] = pipe.busy_until();
  }
  stats_.frame_cycles = rays_.empty() ? 2 : frame_end;
  for (const auto& un : units_) {
    const PipelineStats& ps = un->pipe->stats();
    stats_.points += ps.points, stats_.accesses += ps.accesses, stats_.terminated_rays += ps.terminated_rays;
    stats_.points_skipped += ps.points_skipped, stats_.credit_wait_cycles += ps.credit_wait_cycles;
    stats_.memory_wait_cycles += ps.memory_wait_cycles;
  }
  for (size_t l = 0; l < link_msgs_.size(); ++l)
    if (link_msgs_[l]) {
      const ResourceStats& rs = net_->bank(l).stats();
      stats_.links.push_back({link_name(l), link_msgs_[l], rs.bytes, rs.busy_cycles, rs.wait_cycles});
    }
  qk.set(T * double(stats_.frame_cycles) - sc_core::sc_time_stamp());
  qk.sync();
  stats_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  stats_.cpu_seconds = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
  done_ = true;
}

VoluMemStats MultiUnitModel::volumem_stats() const {
  VoluMemStats s;
  for (const auto& m : mems_) {
    const VoluMemStats q = m->stats();
    s.accesses += q.accesses, s.busy_cycles += q.busy_cycles, s.conflict_cycles += q.conflict_cycles;
    s.zero_lanes += q.zero_lanes, s.host_writes += q.host_writes, s.host_reads += q.host_reads;
    for (int b = 0; b < 8; ++b)
      s.bank_reads[size_t(b)] += q.bank_reads[size_t(b)], s.bank_conflicts[size_t(b)] += q.bank_conflicts[size_t(b)];
  }
  return s;
}

CometStats MultiUnitModel::comet_stats() const {
  CometStats s;
  for (const auto& un : units_) {
    const CometCore* c = &un->pipe->comet();
    s.samples += c->stats.samples, s.composited += c->stats.composited, s.pixels += c->stats.pixels;
    s.early_terminated += c->stats.early_terminated, s.opaque_stops += c->stats.opaque_stops;
    s.discarded += c->stats.discarded;
  }
  return s;
}

}  // namespace vrw::tlmc::vogue
