#include "models/virim/tlm/module_model.h"

#include <tlm_utils/tlm_quantumkeeper.h>

#include <algorithm>
#include <cmath>

#include "models/virim/rtl_models/address_generator.h"
#include "models/virim/rtl_models/bus.h"
#include "models/virim/rtl_models/density_lut.h"
#include "models/virim/rtl_models/dsp_program.h"
#include "models/virim/rtl_models/interpolator.h"
#include "models/virim/rtl_models/latency.h"
#include "models/virim/rtl_models/registers.h"
#include "models/virim/rtl_models/sobel.h"
#include "models/virim/rtl_models/weight_memory.h"
#include "rtl_models/common/params.h"

namespace vrw::tlmc::virim {

namespace rv = rtl::virim;
namespace lat = rtl::virim::latency;

namespace {
rv::VirimParams checked(const rv::VirimParams& p, const std::string& who) {
  p.validate(who);
  return p;
}
vrw::tlmc::ResourceParams bus_params(const rv::VirimParams& p) {
  vrw::tlmc::ResourceParams r;
  r.clock_mhz = p.clock_mhz;
  r.bytes_per_cycle = rv::Bus::kWordBytes;  // one word (density, two gradients) per clock
  r.latency = 0;
  return r;
}
}  // namespace

VirimLt::VirimLt(sc_core::sc_module_name name, const rv::VirimParams& p)
    : sc_module(name),
      p_(checked(p, this->name())),
      T_(1e6 / p.clock_mhz, sc_core::SC_PS),
      dram_(std::string(this->name()) + ".memory", p.memory, p.trace_bank),
      weights_(std::string(this->name()) + ".weight_memory", 8, size_t(1) << (3 * p.weight_frac_bits)),
      bus_("bus", bus_params(p)) {
  p_.master.clock_mhz = p.clock_mhz;
  p_.dsp.validate(std::string(this->name()) + ".dsps");
  p_.master.validate(std::string(this->name()) + ".master_cpu");
  dlut_.assign(size_t(1) << p.voxel_bits, 0);
  bus_socket_.bind(bus_.socket);
  SC_THREAD(run);
}

size_t VirimLt::register_word_count() const { return rv::make_register_layout(lut_bits_, slices_).words(); }

void VirimLt::set_ray_shape(int width, int planes) {
  rtl::check_range(name(), "ray table width", width, 1, 4096);
  rtl::check_range(name(), "ray table planes", planes, 1, 4096);
  rays_.resize(size_t(width + 2) * size_t(planes + 2));
}

void VirimLt::request_start() {
  frame_ = rv::decode_frame(name(), p_, regs_, lut_bits_, slices_, rays_.size());
  frame_.address().validate(name());
  frame_.dsp.validate(name(), frame_.slices);
  dram_.set_dims(frame_.dims[0], frame_.dims[1], frame_.dims[2]);
  running_ = true;
  frame_done_ = false;
  start_ev_.notify(sc_core::SC_ZERO_TIME);
}

void VirimLt::run() {
  for (;;) {
    sc_core::wait(start_ev_);
    frame();
    running_ = false;
    frame_done_ = true;
    done_ev_.notify(sc_core::SC_ZERO_TIME);
  }
}

void VirimLt::frame() {
  const rv::VirimFrame& F = frame_;
  const rv::AddressConfig ac = F.address();
  const int W = F.width, P = F.planes, K = F.slices, R = P + 2, n = p_.dsp.dsps;
  const size_t row_locs = size_t(W + 2);
  const long long cpe = p_.dsp.cycles_per_element, light = static_cast<long long>(p_.dsp.light_pass_cycles) * W;
  const unsigned depth = p_.fifo_depth;
  dram_.new_frame();
  const rv::NeighbourMemoryStats mem0 = dram_.stats();
  // The start edge: the next clock edge (the pin-level control samples the start there).
  const uint64_t start_cycle = uint64_t(std::ceil(sc_core::sc_time_stamp() / T_ - 1e-9));
  tlm_utils::tlm_quantumkeeper qk;
  qk.reset();

  // The position registers, loaded from the ray memory.
  std::vector<int64_t> pos(rays_.size() * 3);
  for (size_t r = 0; r < rays_.size(); ++r)
    for (int a = 0; a < 3; ++a) pos[r * 3 + size_t(a)] = rays_[r].p0[a];
  // The DSPs: plane p on DSP p mod n, each plane's state in DSP-local memory.
  const rv::HeidelbergProgram prog(F.dsp, W, K);
  const int64_t one = int64_t(1) << F.dsp.accum_bits;
  std::vector<rv::PlaneState> planes(static_cast<size_t>(P));
  for (auto& s : planes) s.reset(W, one);
  image_.assign(size_t(P) * size_t(W) * 4, 0);
  struct Dsp {
    long long free = 0, last_take = -1, light = 0, full_wait = 0;
    uint64_t elements = 0, popped = 0;
    unsigned max_occ = 0;
    std::vector<long long> take;  // ring of the last `depth` take edges
    std::vector<uint32_t> push_bins, pop_bins;
    long long shaded = 0, early = 0;
    int planes = 0;
  };
  std::vector<Dsp> dsp(static_cast<size_t>(n));
  for (int d = 0; d < n; ++d) {
    dsp[size_t(d)].take.assign(depth, 0);
    dsp[size_t(d)].planes = P > d ? (P - d + n - 1) / n : 0;
  }
  const uint64_t bin = rv::FifoSampler::kBaseInterval;
  auto count = [&](std::vector<uint32_t>& bins, long long edge) {
    const size_t b = size_t(std::max(0LL, edge - 1)) / bin;
    if (b >= bins.size()) bins.resize(b + 1 + bins.size() / 2, 0);
    ++bins[b];
  };

  // The Sobel's three row buffers and the pipeline's in-flight ring.
  std::vector<uint16_t> lines[3];
  for (auto& l : lines) l.assign(row_locs, 0);
  std::vector<long long> leave(lat::kInFlight, 0);
  size_t loc_no = 0;
  long long mem_free = lat::kFirstAccept, bus_last = -1, mem_last_done = 0;
  uint64_t words = 0, bus_full_stall = 0, bus_rows = 0;
  std::vector<rv::BusWord> row_words(static_cast<size_t>(W));
  tlm::tlm_generic_payload btx;
  vrw::tlmc::CycleStamp stamp;
  btx.set_extension(&stamp);

  for (int k = -1; k <= K; ++k) {
    for (int r = 0; r < R; ++r) {
      const int plane = r - 2, d = plane >= 0 ? plane % n : 0;
      Dsp& D = dsp[size_t(d)];
      int row_n = 0;
      for (int ui = 0; ui <= W + 1; ++ui) {
        // Address generation: every position register steps; with ray clipping only the
        // locations between the ray's entry and exit are generated.
        const size_t ray = size_t(r) * row_locs + size_t(ui);
        const rv::RayRegisters& ry = rays_[ray];
        int64_t* Pp = &pos[ray * 3];
        const bool gen = !F.ray_clip || (k >= ry.gen_lo && k <= ry.gen_hi);
        if (!gen) {
          for (int a = 0; a < 3; ++a) Pp[a] += ry.dp[a];
          lines[size_t(r % 3)][size_t(ui)] = uint16_t(F.outside);  // never part of a word sent
        } else {
          // Memory, density LUT, weight memory, interpolator.
          const rv::Location l = rv::AddressGenerator::split(Pp, ac);
          for (int a = 0; a < 3; ++a) Pp[a] += ry.dp[a];
          rv::Cell cell, dens;
          const long long c = dram_.access(l, cell);
          rv::DensityLut::map(cell, dens, dlut_, p_.voxel_bits);
          rv::Weighted wt;
          rv::WeightMemory::fetch(weights_, dens, dens.waddr, wt);
          lines[size_t(r % 3)][size_t(ui)] = rv::Interpolator::interpolate(wt, p_.weight_bits, p_.density_bits);
          // Timing: the memory accepts when its last read is done and the pipeline has room.
          const long long s = std::max(mem_free, leave[loc_no % lat::kInFlight]);
          mem_free = s + c;
          mem_last_done = mem_free;
          ++loc_no;
        }
        const long long arrive = mem_free + lat::kMemToBus;
        long long out = arrive;
        if (r >= 2 && ui >= 2) {
          // Sobel: the 3x3 window centred at (r-1, ui-1) is complete; its word goes to DSP d.
          const int col = ui - 2;
          rv::PlaneState& ps = planes[size_t(plane)];
          const rv::RayRegisters& cr = rays_[size_t(r - 1) * row_locs + size_t(ui - 1)];
          if (F.ray_clip && !(k >= cr.word_lo && k <= cr.word_hi)) {
            ps.store(k, col, uint16_t(F.outside), 0, 0);  // outside the ray: the DSP skips it
          } else {
            int32_t win[3][3];
            for (int a = 0; a < 3; ++a)
              for (int b = 0; b < 3; ++b) win[a][b] = lines[size_t((r - 2 + a) % 3)][size_t(ui - 2 + b)];
            rv::BusWord w;
            w.rho = uint16_t(win[1][1]);
            rv::Sobel::window(win, p_.density_bits, p_.grad_bits, w.gx, w.gy);
            row_words[size_t(row_n++)] = w;
            // Bus and FIFO: one word per clock, and room in DSP d's FIFO.
            const uint64_t j = D.elements;
            const long long unstalled = std::max(arrive, bus_last + 1);
            const long long room = j >= depth ? D.take[j % depth] + 1 - lat::kBusToFifo : 0;
            const long long b = std::max(unstalled, room);
            if (b > unstalled) bus_full_stall += uint64_t(b - unstalled), D.full_wait += b - unstalled;
            bus_last = b;
            const long long push = b + lat::kBusToFifo;
            const long long take = std::max(push + lat::kFifoToDsp, D.free);
            while (D.popped < j && D.take[D.popped % depth] <= push) ++D.popped;
            D.max_occ = std::max(D.max_occ, unsigned(j + 1 - D.popped));
            D.take[j % depth] = take;
            D.free = take + cpe;
            D.last_take = take;
            ++D.elements;
            ++words;
            count(D.push_bins, push);
            count(D.pop_bins, take);
            out = b;
            ps.store(k, col, w.rho, w.gx, w.gy);  // the DSP program stores the element
          }
        }
        if (gen) leave[(loc_no - 1) % lat::kInFlight] = out;
      }
      if (r >= 2) {
        // The row of slice k is complete: the DSP shades slice k-1 of the plane (and moves light 1).
        rv::PlaneState& ps = planes[size_t(plane)];
        const int ks = k - 1;
        if (ks >= 0 && ks < K) {
          if (prog.slice(ps, ks)) D.free += light, D.light += light;
          if (ks == K - 1) {
            prog.pixels(ps, &image_[size_t(plane) * size_t(W) * 4]);
            D.shaded += ps.shaded, D.early += ps.early_terminated;
          }
        }
      }
      if (row_n > 0) {
        // The row's words cross the bus as one transaction (the bus target grants it).
        stamp.ready = start_cycle + uint64_t(bus_last - row_n + 1);
        btx.set_command(tlm::TLM_WRITE_COMMAND);
        btx.set_address(uint64_t(d));
        btx.set_data_ptr(reinterpret_cast<unsigned char*>(row_words.data()));
        btx.set_data_length(unsigned(row_n) * rv::Bus::kWordBytes);
        btx.set_streaming_width(unsigned(row_n) * rv::Bus::kWordBytes);
        btx.set_byte_enable_ptr(nullptr);
        btx.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
        sc_core::sc_time bd = sc_core::SC_ZERO_TIME;
        bus_socket_->b_transport(btx, bd);
        if (btx.is_response_error()) throw Error(kExitInternal, std::string(name()) + ": bus transfer failed");
        ++bus_rows;
      }
    }
    // Annotate the memory's time so far; sync at the quantum.
    qk.set(T_ * double(start_cycle + uint64_t(mem_free)) - sc_core::sc_time_stamp());
    if (qk.need_sync()) qk.sync();
  }
  btx.clear_extension(&stamp);

  // The DSPs are done one edge before the last would be ready again; then the master CPU.
  long long dsp_done = 0;
  for (const auto& D : dsp) dsp_done = std::max({dsp_done, D.free - 1, D.last_take});
  rv::MasterCpuParams mp = p_.master;
  const uint64_t bytes = uint64_t(W) * uint64_t(P) * rv::MasterCpu::kPixelBytes;
  const auto transfer = static_cast<long long>(rv::MasterCpu::transfer_cycles(bytes, mp));
  const long long end = dsp_done + lat::kDoneToMaster + std::max(1LL, transfer) - 1 + lat::kMasterToControl;
  frame_cycles_ = uint64_t(end);
  qk.set(T_ * double(start_cycle + frame_cycles_) - sc_core::sc_time_stamp());
  qk.sync();

  // Statistics, in the pin-level machine's blocks and fields.
  nlohmann::json j;
  j["address_generator"] = rv::AddressGeneratorStats{frame_cycles_, loc_no, 0, 0};
  rv::NeighbourMemoryStats ms = dram_.stats();
  auto minus = [](uint64_t a, uint64_t b) { return a - b; };
  ms.locations = minus(ms.locations, mem0.locations), ms.bank_reads = minus(ms.bank_reads, mem0.bank_reads);
  ms.page_hits = minus(ms.page_hits, mem0.page_hits), ms.page_misses = minus(ms.page_misses, mem0.page_misses);
  ms.cache_hits = minus(ms.cache_hits, mem0.cache_hits);
  ms.outside_voxels = minus(ms.outside_voxels, mem0.outside_voxels);
  ms.stall_cycles = minus(ms.stall_cycles, mem0.stall_cycles), ms.busy_cycles = minus(ms.busy_cycles, mem0.busy_cycles);
  for (size_t b = 0; b < 8; ++b) {
    ms.bank_page_hits[b] -= mem0.bank_page_hits[b];
    ms.bank_page_misses[b] -= mem0.bank_page_misses[b];
  }
  ms.cycles = frame_cycles_;
  ms.locations_per_cycle = double(ms.locations) / double(std::max<uint64_t>(1, frame_cycles_));
  j["memory"] = ms;
  for (const char* s : {"density_lut", "weight_memory", "interpolator"})
    j[s] = {{"items_in", loc_no}, {"items_out", loc_no}, {"output_stall_cycles", 0}};
  j["sobel"] = {{"items_in", loc_no}, {"items_out", words}, {"output_stall_cycles", bus_full_stall}};
  const auto bt = bus_.total();
  rv::BusStats bs;
  bs.cycles = frame_cycles_, bs.transfers = words, bs.bytes = bt.bytes, bs.full_stall_cycles = bus_full_stall;
  bs.idle_cycles = frame_cycles_ > words ? frame_cycles_ - words : 0;
  bs.utilisation = double(bt.busy_cycles) / double(std::max<uint64_t>(1, frame_cycles_));
  j["bus"] = bs;
  j["bus"]["transactions"] = bus_rows;
  rv::DspArrayStats das;
  das.cycles = uint64_t(dsp_done + 1);
  std::vector<rv::FifoStats> fs;
  rv::FifoSampler sampler;
  sampler.reset(n);
  std::vector<long long> occ(static_cast<size_t>(n), 0);
  std::vector<size_t> at(static_cast<size_t>(n), 0);
  for (int d = 0; d < n; ++d) {
    const Dsp& D = dsp[size_t(d)];
    rv::DspStats s;
    s.elements = D.elements;
    s.light_pass_cycles = uint64_t(D.light);
    s.busy_cycles = D.elements * uint64_t(cpe) + uint64_t(D.light);
    s.idle_cycles = das.cycles > uint64_t(D.free) ? das.cycles - uint64_t(D.free) : 0;
    s.starved_cycles = das.cycles - std::min(das.cycles, s.busy_cycles + s.idle_cycles);
    s.shaded = D.shaded, s.early_terminated = D.early, s.planes = D.planes;
    das.dsp.push_back(s);
    das.elements += s.elements, das.busy_cycles += s.busy_cycles, das.idle_cycles += s.idle_cycles;
    das.starved_cycles += s.starved_cycles;
    fs.push_back({D.elements, D.elements, uint64_t(D.full_wait), s.starved_cycles, D.max_occ});
  }
  das.busy_fraction = double(das.busy_cycles) / double(std::max<uint64_t>(1, das.cycles * uint64_t(n)));
  // FIFO occupancy over time from the push and pop edges (the pin-level sampler's grid).
  while (sampler.next_edge() + 1 <= frame_cycles_) {
    const uint64_t e = sampler.next_edge();
    sampler.sample([&](size_t d) {
      const Dsp& D = dsp[d];
      for (; (at[d] + 1) * bin <= e; ++at[d]) {
        if (at[d] < D.push_bins.size()) occ[d] += D.push_bins[at[d]];
        if (at[d] < D.pop_bins.size()) occ[d] -= D.pop_bins[at[d]];
      }
      return unsigned(std::max(0LL, occ[d]));
    });
  }
  j["fifos"] = fs;
  j["fifo_occupancy"] = sampler.series();
  j["dsps"] = das;
  j["master_cpu"] = rv::MasterCpuStats{bytes, uint64_t(transfer)};
  j["timing"] = {{"memory_last_read_edge", mem_last_done}, {"last_bus_edge", bus_last}, {"dsps_done_edge", dsp_done}};
  stats_ = j;
}

}  // namespace vrw::tlmc::virim
