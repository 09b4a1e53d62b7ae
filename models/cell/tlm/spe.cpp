#include "models/cell/tlm/spe.h"

#include <algorithm>

#include "reference/error.h"

namespace vrw::cellbe {

Spe::Spe(sc_core::sc_module_name name, int index, const CellParams& p)
    : sc_module(name),
      in_mbox("in_mbox", p.mfc.inbound_mailbox),
      out_mbox("out_mbox", p.mfc.outbound_mailbox),
      index_(index),
      p_(p),
      spu_(p.spu),
      ls_(std::string("cell.SPE") + std::to_string(index), uint32_t(p.sw.ls_bytes)) {
  SC_THREAD(run);
}

void Spe::set_state(int s) {
  state_ = s;
  state_sig_.write(s);
}

void Spe::sync() {
  const sc_core::sc_time t = cycles_to_time(spu_.cycle(), p_.core_mhz);
  if (t > sc_core::sc_time_stamp()) sc_core::wait(t - sc_core::sc_time_stamp());
}

void Spe::run() {
  start_cycle_ = time_to_cycles(sc_core::sc_time_stamp(), p_.core_mhz);
  spu_.advance_to(start_cycle_);
  set_state(kComputing);
  if (program_) program_(*this);
  tag_wait(0xffffffffu);  // the program ends when its last put has landed
  sync();
  done_cycle_ = spu_.cycle();
  set_state(kDone);
}

void Spe::hazard(const Hazard& h) {
  ++st_.hazards;
  if (hazards_.size() < 100) hazards_.push_back(h);
  if (hazards_fatal_) throw Error(kExitInternal, h.what);
}

void Spe::command(bool get, uint32_t lsa, uint64_t ea, uint32_t size, int tag) {
  const std::string who = "cell.SPE" + std::to_string(index_) + (get ? " mfc_get" : " mfc_put");
  const auto& m = p_.mfc;
  // [HB] ch.19: 1, 2, 4, 8 bytes naturally aligned, or a multiple of 16 up to 16 KB,
  // 16-byte aligned; the local-store and effective addresses agree in their low 4 bits.
  const bool small = size == 1 || size == 2 || size == 4 || size == 8;
  if (!small && (size == 0 || size % uint32_t(m.min_align) != 0 || size > uint32_t(m.max_dma_bytes)))
    throw Error(kExitInternal, who + ": size " + std::to_string(size) + " bytes is not 1, 2, 4, 8 or a multiple of " +
                                   std::to_string(m.min_align) + " up to " + std::to_string(m.max_dma_bytes));
  const uint32_t align = small ? size : uint32_t(m.min_align);
  if (lsa % align || ea % align || (lsa & 15u) != (ea & 15u))
    throw Error(kExitInternal, who + ": local store 0x" + LocalStore::hex(lsa) + " / effective address 0x" +
                                   LocalStore::hex(ea) + " of a " + std::to_string(size) + "-byte transfer are not " +
                                   std::to_string(align) + "-byte aligned");
  if (tag < 0 || tag >= m.tag_groups)
    throw Error(kExitInternal,
                who + ": tag " + std::to_string(tag) + " is not a tag group 0.." + std::to_string(m.tag_groups - 1));
  if (uint64_t(lsa) + size > ls_.size())
    throw Error(kExitInternal, who + ": local store 0x" + LocalStore::hex(lsa) + "+" + std::to_string(size) +
                                   " is beyond the local store");
  // Channel writes (LSA, EAH, EAL, size, tag, command): six odd-pipe instructions.
  uint64_t r = spu_.cycle();
  for (int i = 0; i < 6; ++i) r = spu_.issue(Pipe::kOdd, 2, spu_.cycle());
  // Queue full: the command channel blocks until an entry retires.
  auto retire = [&](uint64_t now) {
    queue_.erase(std::remove_if(queue_.begin(), queue_.end(), [&](const Cmd& c) { return c.complete <= now; }),
                 queue_.end());
  };
  retire(spu_.cycle());
  if (int(queue_.size()) >= m.queue_entries) {
    ++st_.queue_full_stalls;
    uint64_t first = UINT64_MAX;
    for (const Cmd& c : queue_) first = std::min(first, c.complete);
    const uint64_t before = spu_.cycle();
    set_state(kTagWait);
    spu_.advance_to(first);
    st_.dma_wait_cycles += spu_.cycle() - before;
    retire(spu_.cycle());
    set_state(kComputing);
  }
  sync();
  BusStamp stamp;
  stamp.stop = stop();
  stamp.ready = spu_.cycle() + uint64_t(m.issue_core_cycles);
  tlm::tlm_generic_payload tx;
  std::vector<uint8_t> data(size);
  if (!get) {
    Hazard h;
    // A put reads the local store: bytes a get is still writing are a hazard.
    if (ls_.check(lsa, size, spu_.cycle(), false, &h)) hazard(h);
    std::memcpy(data.data(), ls_.raw() + lsa, size);
  }
  tx.set_command(get ? tlm::TLM_READ_COMMAND : tlm::TLM_WRITE_COMMAND);
  tx.set_address(ea);
  tx.set_data_ptr(data.data());
  tx.set_data_length(size);
  tx.set_streaming_width(size);
  tx.set_byte_enable_ptr(nullptr);
  tx.set_extension(&stamp);
  sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
  socket->b_transport(tx, delay);
  tx.clear_extension(&stamp);
  if (tx.get_response_status() != tlm::TLM_OK_RESPONSE)
    throw Error(kExitInternal, who + ": effective address 0x" + LocalStore::hex(ea) + "+" + std::to_string(size) +
                                   " is outside every main-memory region");
  ls_.add_pending({lsa, size, tag, get, stamp.end, get ? std::move(data) : std::vector<uint8_t>{}});
  queue_.push_back({stamp.end, tag});
  st_.max_queue_depth = std::max(st_.max_queue_depth, int(queue_.size()));
  queue_sig_.write(int(queue_.size()));
  ++(get ? st_.dma_gets : st_.dma_puts);
  st_.dma_bytes += size;
  if (ea % uint64_t(m.best_align) || size % uint32_t(m.best_align)) ++st_.dma_not_128_aligned;
  (void)r;
}

void Spe::tag_wait(uint32_t mask) {
  ++st_.tag_waits;
  spu_.issue(Pipe::kOdd, 6, spu_.cycle());  // rdch MFC_RdTagStat
  const uint64_t t = ls_.last_completion(mask);
  if (t > spu_.cycle()) {
    set_state(kTagWait);
    const uint64_t before = spu_.cycle();
    spu_.advance_to(t);
    st_.dma_wait_cycles += spu_.cycle() - before;
    sync();
    set_state(kComputing);
  }
  ls_.retire(spu_.cycle());
  queue_.erase(std::remove_if(queue_.begin(), queue_.end(), [&](const Cmd& c) { return c.complete <= spu_.cycle(); }),
               queue_.end());
  queue_sig_.write(int(queue_.size()));
}

const uint8_t* Spe::load(uint32_t lsa, uint32_t bytes, uint64_t addr_ready, uint64_t* ready) {
  *ready = spu_.issue(Pipe::kOdd, p_.spu.load, addr_ready);
  Hazard h;
  if (ls_.check(lsa, bytes, spu_.cycle(), false, &h)) hazard(h);
  return ls_.raw() + lsa;
}

uint8_t* Spe::store(uint32_t lsa, uint32_t bytes, uint64_t data_ready) {
  spu_.issue(Pipe::kOdd, p_.spu.load, data_ready);
  Hazard h;
  if (ls_.check(lsa, bytes, spu_.cycle(), true, &h)) hazard(h);
  return ls_.raw() + lsa;
}

uint32_t Spe::read_mailbox() {
  ++st_.mailbox_reads;
  sync();
  uint32_t v;
  if (!in_mbox.nb_read(v)) {
    set_state(kIdle);
    const uint64_t before = spu_.cycle();
    v = in_mbox.read();
    spu_.advance_to(time_to_cycles(sc_core::sc_time_stamp(), p_.core_mhz));
    st_.idle_cycles += spu_.cycle() - before;
    set_state(kComputing);
  }
  spu_.issue(Pipe::kOdd, 6, spu_.cycle());  // rdch SPU_RdInMbox
  return v;
}

void Spe::write_mailbox(uint32_t v) {
  ++st_.mailbox_writes;
  spu_.issue(Pipe::kOdd, 6, spu_.cycle());  // wrch SPU_WrOutMbox
  sync();
  if (!out_mbox.nb_write(v)) {
    set_state(kMailboxWait);
    const uint64_t before = spu_.cycle();
    out_mbox.write(v);
    spu_.advance_to(time_to_cycles(sc_core::sc_time_stamp(), p_.core_mhz));
    st_.idle_cycles += spu_.cycle() - before;
    set_state(kComputing);
  }
}

SpeStats Spe::stats() const {
  SpeStats s = st_;
  const uint64_t end = done_cycle_ ? done_cycle_ : spu_.cycle();
  s.total_cycles = end - start_cycle_;
  s.busy_cycles = s.total_cycles - std::min(s.total_cycles, s.dma_wait_cycles + s.idle_cycles);
  s.ls_high_water = ls_.high_water();
  s.core = spu_.stats();
  return s;
}

void Spe::trace(sc::VcdTrace& vcd) {
  const std::string n = "SPE" + std::to_string(index_);
  vcd.trace(state_sig_, n + ".state");
  vcd.trace(queue_sig_, n + ".mfc_queue");
}

}  // namespace vrw::cellbe
