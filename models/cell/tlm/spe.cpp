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
  const std::string n = "cell.SPE" + std::to_string(index);
  name_[0] = n + " mfc_get", name_[1] = n + " mfc_put", name_[2] = n + " mfc_getl", name_[3] = n + " mfc_putl";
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

std::string Spe::where(const std::string& who, int element) {
  return element < 0 ? who : who + " list element " + std::to_string(element);
}

void Spe::check_transfer(const std::string& who0, int element, uint32_t lsa, uint64_t ea, uint32_t size) const {
  const auto& m = p_.mfc;
  // [HB] ch.19: 1, 2, 4, 8 bytes naturally aligned, or a multiple of 16 up to 16 KB,
  // 16-byte aligned; the local-store and effective addresses agree in their low 4 bits.
  const bool small = size == 1 || size == 2 || size == 4 || size == 8;
  if (!small && (size == 0 || size % uint32_t(m.min_align) != 0 || size > uint32_t(m.max_dma_bytes)))
    throw Error(kExitInternal, where(who0, element) + ": size " + std::to_string(size) +
                                   " bytes is not 1, 2, 4, 8 or a multiple of " + std::to_string(m.min_align) +
                                   " up to " + std::to_string(m.max_dma_bytes));
  const uint32_t align = small ? size : uint32_t(m.min_align);
  if (lsa % align || ea % align || (lsa & 15u) != (ea & 15u))
    throw Error(kExitInternal, where(who0, element) + ": local store 0x" + LocalStore::hex(lsa) +
                                   " / effective address 0x" + LocalStore::hex(ea) + " of a " + std::to_string(size) +
                                   "-byte transfer are not " + std::to_string(align) + "-byte aligned");
  if (uint64_t(lsa) + size > ls_.size())
    throw Error(kExitInternal, where(who0, element) + ": local store 0x" + LocalStore::hex(lsa) + "+" +
                                   std::to_string(size) + " is beyond the local store");
}

void Spe::check_tag(const std::string& who, int tag) const {
  if (tag < 0 || tag >= p_.mfc.tag_groups)
    throw Error(kExitInternal, who + ": tag " + std::to_string(tag) + " is not a tag group 0.." +
                                   std::to_string(p_.mfc.tag_groups - 1));
}

void Spe::channel_writes() {
  // Channel writes (LSA, EAH, EAL, size, tag, command): six odd-pipe instructions.
  for (int i = 0; i < 6; ++i) spu_.issue(Pipe::kOdd, 2, spu_.cycle());
}

void Spe::wait_queue_entry(const std::string& who) {
  // Queue full: the command channel blocks until an entry retires.
  auto retire = [&](uint64_t now) {
    queue_.erase(std::remove_if(queue_.begin(), queue_.end(), [&](const Cmd& c) { return c.complete <= now; }),
                 queue_.end());
  };
  retire(spu_.cycle());
  if (int(queue_.size()) < p_.mfc.queue_entries) return;
  ++st_.queue_full_stalls;
  uint64_t first = UINT64_MAX;
  for (const Cmd& c : queue_) first = std::min(first, c.complete);
  if (first == UINT64_MAX)
    throw Error(kExitInternal, who + ": the MFC queue is full of stalled DMA lists (no list_stall_ack): the SPU " +
                                   "would wait forever");
  const uint64_t before = spu_.cycle();
  set_state(kTagWait);
  spu_.advance_to(first);
  st_.dma_wait_cycles += spu_.cycle() - before;
  retire(spu_.cycle());
  set_state(kComputing);
}

uint64_t Spe::transfer(const std::string& who, int element, bool get, uint32_t lsa, uint64_t ea, uint32_t size, int tag,
                       uint64_t ready) {
  BusStamp stamp;
  stamp.stop = stop();
  stamp.ready = ready;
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
    throw Error(kExitInternal, where(who, element) + ": effective address 0x" + LocalStore::hex(ea) + "+" +
                                   std::to_string(size) + " is outside every main-memory region");
  ls_.add_pending({lsa, size, tag, get, stamp.end, get ? std::move(data) : std::vector<uint8_t>{}});
  ++(get ? st_.dma_gets : st_.dma_puts);
  st_.dma_bytes += size;
  if (ea % uint64_t(p_.mfc.best_align) || size % uint32_t(p_.mfc.best_align)) ++st_.dma_not_128_aligned;
  return stamp.end;
}

void Spe::command(bool get, uint32_t lsa, uint64_t ea, uint32_t size, int tag) {
  const std::string& who = name_[get ? 0 : 1];
  check_transfer(who, -1, lsa, ea, size);
  check_tag(who, tag);
  channel_writes();
  wait_queue_entry(who);
  sync();
  const uint64_t end = transfer(who, -1, get, lsa, ea, size, tag, spu_.cycle() + uint64_t(p_.mfc.issue_core_cycles));
  queue_.push_back({end, tag, next_id_++});
  st_.max_queue_depth = std::max(st_.max_queue_depth, int(queue_.size()));
  queue_sig_.write(int(queue_.size()));
}

void Spe::list_command(bool get, uint32_t lsa, uint64_t ea, uint32_t list_lsa, uint32_t list_bytes, int tag) {
  const std::string& who = name_[get ? 2 : 3];
  const uint32_t n = list_bytes / 8;
  // [HB] ch.19: the list is 8-byte aligned in the local store, 1..2048 elements of 8 bytes.
  if (list_bytes == 0 || list_bytes % 8 || n > uint32_t(p_.mfc.max_list_elements))
    throw Error(kExitInternal, who + ": list size " + std::to_string(list_bytes) + " bytes is not 1 to " +
                                   std::to_string(p_.mfc.max_list_elements) + " elements of 8 bytes");
  if (list_lsa % 8 || uint64_t(list_lsa) + list_bytes > ls_.size())
    throw Error(kExitInternal, who + ": list at local store 0x" + LocalStore::hex(list_lsa) +
                                   " is not 8-byte aligned inside the local store");
  check_tag(who, tag);
  channel_writes();
  wait_queue_entry(who);
  sync();
  ++st_.dma_lists;
  List l{get, tag, next_id_++, ea & ~uint64_t(0xffffffffu), lsa, list_lsa, int(n), 0, 0, 0, false};
  queue_.push_back({UINT64_MAX, tag, l.id});
  st_.max_queue_depth = std::max(st_.max_queue_depth, int(queue_.size()));
  queue_sig_.write(int(queue_.size()));
  run_list(l, spu_.cycle() + uint64_t(p_.mfc.issue_core_cycles));
}

// The MFC unrolls a list: it reads each element from the local store when it reaches it (so
// the SPU may rewrite the elements after a stall point before it acknowledges), checks it as
// it checks a single transfer, and issues its transfer; the elements' transfers overlap.
void Spe::run_list(List& l, uint64_t ready) {
  const std::string& who = name_[l.get ? 2 : 3];
  for (; l.next < l.n; ++l.next) {
    const uint32_t at = l.list_lsa + 8u * uint32_t(l.next);
    Hazard h;
    if (ls_.check(at, 8, spu_.cycle(), false, &h)) hazard(h);  // a get still writing the list
    MfcListElement e;
    std::memcpy(&e, ls_.raw() + at, 8);
    if (e.size_notify & 0x7fff0000u)
      throw Error(kExitInternal,
                  where(who, l.next) + ": reserved bits set in word 0x" + LocalStore::hex(e.size_notify));
    const uint32_t size = e.size_notify & 0xffffu;
    const uint64_t ea = l.eah | e.eal;
    check_transfer(who, l.next, l.lsa, ea, size);
    const uint64_t end = transfer(who, l.next, l.get, l.lsa, ea, size, l.tag, ready);
    ++st_.dma_list_elements;
    l.end = std::max(l.end, end);
    ready += uint64_t(p_.mfc.list_element_core_cycles);
    // CHOICE (our reading of [HB] ch.19): an element under 16 bytes still takes its own
    // quadword of the local-store area; the next element starts at the next 16-byte boundary.
    l.lsa += size < 16 ? 16 - (l.lsa & 15u) : size;
    if (e.size_notify >> 31) {
      // Stall-and-notify: the list stops after this element until the SPU acknowledges.
      ++l.next;
      l.stalled = true;
      l.stall_at = end;
      ++st_.list_stalls;
      stalled_.push_back(l);
      return;
    }
  }
  for (Cmd& c : queue_)
    if (c.id == l.id) c.complete = l.end;
}

void Spe::store_list(uint32_t list_lsa, const MfcListElement* e, int n, uint64_t ready) {
  uint64_t t = ready;
  for (int k = 0; k < n; ++k) {
    t = std::max(t, spu_.issue(Pipe::kEven, p_.spu.fx, ready));  // size | notify into the word
    t = std::max(t, spu_.issue(Pipe::kOdd, p_.spu.shuf, t));     // the element into its quadword half
    if (k % 2 == 1 || k == n - 1)
      std::memcpy(store(list_lsa + 16u * uint32_t(k / 2), 16, t), e + (k & ~1), k % 2 ? 16 : 8);
  }
}

uint32_t Spe::read_list_stall_status() {
  spu_.issue(Pipe::kOdd, 6, spu_.cycle());  // rdch MFC_RdListStallStat
  if (stalled_.empty())
    throw Error(kExitInternal,
                "cell.SPE" + std::to_string(index_) +
                    ": read of the list stall status with no DMA list stalled: the SPU would wait forever");
  uint64_t first = UINT64_MAX;
  for (const List& l : stalled_) first = std::min(first, l.stall_at);
  if (first > spu_.cycle()) {
    set_state(kTagWait);
    const uint64_t before = spu_.cycle();
    spu_.advance_to(first);
    st_.dma_wait_cycles += spu_.cycle() - before;
    sync();
    set_state(kComputing);
  }
  uint32_t mask = 0;
  for (const List& l : stalled_)
    if (l.stall_at <= spu_.cycle()) mask |= 1u << l.tag;
  return mask;
}

void Spe::list_stall_ack(int tag) {
  const std::string who = "cell.SPE" + std::to_string(index_) + " list_stall_ack";
  check_tag(who, tag);
  spu_.issue(Pipe::kOdd, 2, spu_.cycle());  // wrch MFC_WrListStallAck
  auto it = std::find_if(stalled_.begin(), stalled_.end(), [&](const List& l) { return l.tag == tag; });
  if (it == stalled_.end())
    throw Error(kExitInternal, who + ": no DMA list of tag " + std::to_string(tag) + " is stalled");
  List l = *it;
  stalled_.erase(it);
  if (l.stall_at > spu_.cycle()) spu_.advance_to(l.stall_at);  // the stall is seen only once it happened
  sync();
  l.stalled = false;
  run_list(l, spu_.cycle() + uint64_t(p_.mfc.list_element_core_cycles));
}

void Spe::tag_wait(uint32_t mask) {
  ++st_.tag_waits;
  for (const List& l : stalled_)
    if (mask >> l.tag & 1)
      throw Error(kExitInternal, "cell.SPE" + std::to_string(index_) + ": tag wait on tag " + std::to_string(l.tag) +
                                     " whose DMA list is stalled after element " + std::to_string(l.next - 1) +
                                     " (stall-and-notify, no list_stall_ack): the SPU would wait forever");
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
