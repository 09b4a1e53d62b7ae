#include "models/cube3/tlm/timing_model.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "models/cube3/rtl_models/latency.h"
#include "models/cube3/tlm/cfb_target.h"

namespace vrw::tlmc::cube3 {

void TimingParams::validate(const std::string& who) const {
  rtl::cube3::CfbParams{n, mapping}.validate(who);
  if (bus_width < 1 || bus_width > n) throw param_error(who + ": bus width must be 1..n voxels per cycle");
  if (!(bus_mhz > 0) || !std::isfinite(bus_mhz)) throw param_error(who + ": bus clock must be positive");
  if (ray_buffer_slots < 2) throw param_error(who + ": at least two ray-buffer slots");
}

namespace {
// Validates before the members are built (the Fast Bus target takes the width).
vrw::tlmc::ResourceParams bus_params(const TimingParams& p, const std::string& who) {
  p.validate(who);
  vrw::tlmc::ResourceParams r;
  r.clock_mhz = p.bus_mhz;
  r.bytes_per_cycle = unsigned(2 * p.bus_width);  // 16-bit voxels: ceil(n / width) cycles per beam
  r.latency = 0;
  return r;
}
}  // namespace

Cube3Timing::Cube3Timing(sc_core::sc_module_name name, const TimingParams& p)
    : sc_module(name),
      p_(p),
      fast_bus_("FastBus", bus_params(p, std::string(name))),
      fast_bus_at_("FastBusAt", FastBusAtParams{p.n, p.bus_width, p.bus_mhz}) {
  bus_.bind(fast_bus_.socket);
  bus_at_.bind(fast_bus_at_.socket);
  bus_at_.register_nb_transport_bw(this, &Cube3Timing::nb_transport_bw);
  slots_.assign(size_t(p_.ray_buffer_slots), std::vector<uint16_t>(size_t(p_.n) * size_t(2 * p_.n + 3), 0));
  SC_THREAD(run);
}

void Cube3Timing::configure(const TimingFrame& f) {
  if (int(f.seq.tw.size()) != p_.n || int(f.seq.tu.size()) != p_.n)
    throw param_error(std::string(name()) + ": templates must have n entries");
  if (f.rays < 3 || f.rays + 1 > 2 * p_.n + 3) throw param_error(std::string(name()) + ": base plane does not fit");
  f_ = f;
  configured_ = true;
}

tlm::tlm_sync_enum Cube3Timing::nb_transport_bw(tlm::tlm_generic_payload&, tlm::tlm_phase& ph, sc_core::sc_time&) {
  if (ph == tlm::END_REQ) {
    end_req_.notify(sc_core::SC_ZERO_TIME);
    return tlm::TLM_ACCEPTED;
  }
  if (ph == tlm::BEGIN_RESP) {
    begin_resp_.notify(sc_core::SC_ZERO_TIME);
    return tlm::TLM_COMPLETED;  // no END_RESP phase needed
  }
  throw Error(kExitInternal, std::string(name()) + ": unexpected phase from the Fast Bus");
}

void Cube3Timing::run() {
  if (!configured_) return;
  const auto wall0 = std::chrono::steady_clock::now();
  namespace lat = rtl::cube3::latency;
  const int n = p_.n, S = p_.ray_buffer_slots, L = rtl::log2_exact(n);
  const sc_core::sc_time T(1e6 / p_.bus_mhz, sc_core::SC_PS);
  const int first = f_.seq.first_prp, last = f_.seq.last_prp, R = f_.rays;
  const auto& d = f_.seq.dims;
  tlm_utils::tlm_quantumkeeper qk;  // the global quantum is the bench's (Simulation)
  qk.reset();
  const size_t np = size_t(last - first + 1);
  std::vector<int64_t> loaded(np, 0), freed(np, 0);
  std::vector<uint16_t> beam(static_cast<size_t>(n));
  tlm::tlm_generic_payload tx, btx;
  vrw::tlmc::CycleStamp stamp;
  btx.set_extension(&stamp);
  // Cycle bookkeeping (edge numbers after the start edge 0), as in the pin-level blocks.
  int64_t cfb_next = lat::kCfbAcceptEdge, bus_free = 0, reader_free = lat::kReaderFirstEdge;
  std::vector<int64_t> recent(lat::kBeamsInFlight, 0);  // bus start edges of the beams in flight
  uint64_t beam_no = 0;
  // Completes PRPs up to j: the reader takes the pair (i-1, i) in R + 1 columns, one per clock.
  // Perspective: scanline i alone (its own beams; its top row may be the scanline above's), in
  // the same R + 1 clocks, with the credit one scanline ahead (two "slots").
  const bool persp = f_.seq.perspective;
  const int slots = persp ? 2 : S;
  int done_prp = first;  // PRPs [first, done_prp) have their load time
  auto complete_up_to = [&](int j) {
    for (; done_prp <= std::min(j, persp ? last - 1 : last); ++done_prp) {
      const size_t ji = size_t(done_prp - first);
      if (persp) {
        const int64_t avail = loaded[ji];
        const int64_t rstart = std::max(reader_free, avail);
        stats_.reader_wait_cycles += uint64_t(std::max<int64_t>(0, avail - reader_free));
        freed[ji] = rstart + R;
        reader_free = rstart + R + lat::kReaderPairOverhead;
        continue;
      }
      if (done_prp == first) continue;
      const int64_t avail = std::max(loaded[ji - 1], loaded[ji]);
      const int64_t rstart = std::max(reader_free, avail);
      stats_.reader_wait_cycles += uint64_t(std::max<int64_t>(0, avail - reader_free));
      freed[ji - 1] = rstart + R;
      reader_free = rstart + R + lat::kReaderPairOverhead;
    }
  };
  rtl::cube3::BeamSweep sweep(f_.seq, n);
  rtl::cube3::SweepBeam sb;
  int cur = std::numeric_limits<int>::min();  // PRP of the previous beam
  while (sweep.next(sb)) {
    const int j = sb.prp, t = sb.t;
    // A new PRP: every PRP before it has all its beams (the sweep is PRP by PRP).
    if (j != cur) complete_up_to(j - 1), cur = j;
    const bool data = !sb.discard;
    const size_t ji = size_t(j - first);
    const int64_t credit = !data || j <= first + slots - 1 ? 0 : freed[size_t(j - slots - first)] + lat::kCreditLatency;
    {
      tx.set_command(tlm::TLM_READ_COMMAND);
      tx.set_address(kCfbBeams + 2ull * n * ((uint64_t(sb.axis) * n + sb.c0) * n + sb.c1));
      tx.set_data_ptr(reinterpret_cast<unsigned char*>(beam.data()));
      tx.set_data_length(unsigned(2 * n));
      tx.set_streaming_width(unsigned(2 * n));
      tx.set_byte_enable_ptr(nullptr);
      tx.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
      sc_core::sc_time acc = sc_core::SC_ZERO_TIME;
      cfb->b_transport(tx, acc);
      if (tx.is_response_error()) throw Error(kExitInternal, std::string(name()) + ": CFB beam read failed");
      ++stats_.transactions;
      const int64_t m = std::llround(acc / T);
      const int64_t acc_start = std::max(cfb_next, recent[beam_no % lat::kBeamsInFlight]);
      const int64_t acc_done = acc_start + m - 1;
      cfb_next = acc_done + 1;
      // Fast Bus transfer into the PRP's ray-buffer slot: the beam is ready when the CFB has
      // read it and its PRP has a slot (credit); the bus target grants it when the bus is free.
      const int64_t ready = std::max(acc_done + 1, credit);
      const int64_t unstalled = std::max<int64_t>(
          acc_done + 1, int64_t(p_.fast_bus_at ? fast_bus_at_.free_at() : fast_bus_.bank(0).free_at()));
      stamp.ready = uint64_t(ready);
      btx.set_command(tlm::TLM_WRITE_COMMAND);
      btx.set_address(0);
      btx.set_data_ptr(reinterpret_cast<unsigned char*>(beam.data()));
      btx.set_data_length(unsigned(2 * n));
      btx.set_streaming_width(unsigned(2 * n));
      btx.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
      if (p_.fast_bus_at) {
        // BEGIN_REQ when the beam is ready; the grant (END_REQ) and the last word (BEGIN_RESP)
        // come back in simulated time.
        const sc_core::sc_time now = sc_core::sc_time_stamp(), at = T * double(ready);
        sc_core::sc_time d = at > now ? at - now : sc_core::SC_ZERO_TIME;
        tlm::tlm_phase ph = tlm::BEGIN_REQ;
        bus_at_->nb_transport_fw(btx, ph, d);
        wait(end_req_);
        stamp.start = uint64_t(std::llround(sc_core::sc_time_stamp() / T));
        wait(begin_resp_);
        stamp.end = uint64_t(std::llround(sc_core::sc_time_stamp() / T));
        ++stats_.syncs;
      } else {
        sc_core::sc_time bd = sc_core::SC_ZERO_TIME;
        bus_->b_transport(btx, bd);
      }
      if (btx.is_response_error()) throw Error(kExitInternal, std::string(name()) + ": Fast Bus transfer failed");
      const int64_t start = int64_t(stamp.start);
      stats_.credit_stall_cycles += uint64_t(std::max<int64_t>(0, start - unstalled));
      bus_free = int64_t(stamp.end);
      recent[beam_no % lat::kBeamsInFlight] = start;
      ++beam_no;
      stats_.bus_busy_cycles += stamp.end - stamp.start;
      stats_.bus_voxels += uint64_t(n);
      ++stats_.beams;
      if (data && persp) {
        loaded[ji] = bus_free;  // the beam lands in its slice's row registers
      } else if (data) {
        auto& slot = slots_[size_t(((j - first) % S + S) % S)];
        const int shift = -f_.seq.tu[size_t(t)] - f_.seq.col0;
        for (int p = 0; p < n; ++p) {
          const int u = f_.seq.flip[0] ? d[0] - 1 - p : p;
          if (u >= 0 && u < d[0]) slot[size_t(t) * size_t(2 * n + 3) + size_t(shift + u)] = beam[size_t(p)];
        }
        // Complete one edge after its last word (0: no row inside, complete at once).
        loaded[ji] = bus_free;
      } else {
        ++stats_.discarded_beams;
      }
      if (p_.fast_bus_at) continue;  // the phases kept simulated time
      qk.set(T * double(bus_free) - sc_core::sc_time_stamp());
      if (qk.need_sync()) {
        qk.sync();
        ++stats_.syncs;
      }
    }
  }
  complete_up_to(persp ? last - 1 : last);
  // The last pixel, or the last beam of the sweep if it crosses the bus later (its last word
  // reaches the ray buffers one edge before bus_free, the edge its PRP could be read).
  const int64_t end_edge = std::max(reader_free - lat::kReaderPairOverhead + lat::frame_tail(L), bus_free - 1);
  stats_.frame_cycles = uint64_t(end_edge + 1);
  if (p_.fast_bus_at) {
    if (T * double(stats_.frame_cycles) > sc_core::sc_time_stamp())
      wait(T * double(stats_.frame_cycles) - sc_core::sc_time_stamp());
  } else {
    qk.set(T * double(stats_.frame_cycles) - sc_core::sc_time_stamp());
    qk.sync();
  }
  stats_.frame_seconds = double(stats_.frame_cycles) / (p_.bus_mhz * 1e6);
  stats_.frame_rate_hz = 1.0 / stats_.frame_seconds;
  stats_.bus_utilisation = double(stats_.bus_busy_cycles) / double(stats_.frame_cycles);
  stats_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  btx.clear_extension(&stamp);
  done_ = true;
}

}  // namespace vrw::tlmc::cube3
