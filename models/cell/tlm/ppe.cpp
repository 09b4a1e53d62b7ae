#include "models/cell/tlm/ppe.h"

#include "reference/error.h"

namespace vrw::cellbe {

CacheTags::CacheTags(int bytes, int ways, int line) : ways_(ways), sets_(bytes / line / ways), shift_(0) {
  while ((1 << shift_) < line) ++shift_;
  tag_.assign(size_t(sets_) * size_t(ways_), UINT64_MAX);
  age_.assign(tag_.size(), 0);
}

bool CacheTags::access(uint64_t addr) {
  const uint64_t line = addr >> shift_;
  const size_t set = size_t(line % uint64_t(sets_)) * size_t(ways_);
  ++clock_;
  size_t victim = set;
  for (size_t w = set; w < set + size_t(ways_); ++w) {
    if (tag_[w] == line) {
      age_[w] = clock_;
      return true;
    }
    if (age_[w] < age_[victim]) victim = w;
  }
  tag_[victim] = line;
  age_[victim] = clock_;
  return false;
}

Ppe::Ppe(sc_core::sc_module_name name, const CellParams& p, uint8_t* memory)
    : sc_module(name),
      p_(p),
      mem_(memory),
      core_(p.ppe),
      l1_(p.ppe.l1_bytes, p.ppe.l1_ways, p.ppe.line_bytes),
      l2_(p.ppe.l2_bytes, p.ppe.l2_ways, p.ppe.line_bytes),
      line_(size_t(p.ppe.line_bytes)) {
  SC_THREAD(run);
}

void Ppe::sync() {
  const sc_core::sc_time t = cycles_to_time(core_.cycle(), p_.core_mhz);
  if (t > sc_core::sc_time_stamp()) sc_core::wait(t - sc_core::sc_time_stamp());
}

void Ppe::run() {
  if (program_) program_(*this);
  sync();
  done_ = core_.cycle();
}

const uint8_t* Ppe::load(uint64_t ea, uint32_t bytes, uint64_t addr_ready, uint64_t* ready) {
  ++st_.loads;
  const uint64_t issue = core_.issue(Pipe::kOdd, 0, addr_ready);  // issue slot; latency below
  uint64_t done = issue + uint64_t(p_.ppe.load);
  const uint64_t line = uint64_t(p_.ppe.line_bytes);
  for (uint64_t a = ea & ~(line - 1); a < ea + bytes; a += line) {
    if (l1_.access(a)) continue;
    ++st_.l1_misses;
    if (l2_.access(a)) {
      done = std::max(done, issue + uint64_t(p_.ppe.l2_hit));
      continue;
    }
    ++st_.l2_misses;
    // An L2 miss: a 128-byte line from memory over the EIB (the in-order PPE stalls on it).
    core_.advance_to(issue);
    sync();
    BusStamp st;
    st.stop = kStopPpe;
    st.ready = issue + uint64_t(p_.ppe.l2_hit);
    tlm::tlm_generic_payload tx;
    tx.set_command(tlm::TLM_READ_COMMAND);
    tx.set_address(a);
    tx.set_data_ptr(line_.data());
    tx.set_data_length(uint32_t(line));
    tx.set_streaming_width(uint32_t(line));
    tx.set_byte_enable_ptr(nullptr);
    tx.set_extension(&st);
    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    socket->b_transport(tx, delay);
    tx.clear_extension(&st);
    if (tx.get_response_status() != tlm::TLM_OK_RESPONSE)
      throw Error(kExitInternal, "cell.PPE: load from 0x" + LocalStore::hex(ea) + " outside every main-memory region");
    done = std::max(done, st.end);
  }
  // In order: the PPE stalls until the data is there when it uses it; the value's ready
  // time carries that (memory stalls counted when the miss went to memory).
  if (done > issue + uint64_t(p_.ppe.l2_hit)) st_.memory_stall_cycles += done - issue;
  *ready = done;
  return mem_ + ea;
}

uint8_t* Ppe::store(uint64_t ea, uint32_t bytes, uint64_t data_ready) {
  core_.issue(Pipe::kOdd, 1, data_ready);
  const uint64_t line = uint64_t(p_.ppe.line_bytes);
  for (uint64_t a = ea & ~(line - 1); a < ea + bytes; a += line) l2_.access(a), l1_.access(a);
  return mem_ + ea;
}

void Ppe::syscall(int cycles) {
  core_.advance_to(core_.cycle() + uint64_t(cycles));
  st_.syscall_cycles += uint64_t(cycles);
}

int Ppe::mbox_status(int spe) {
  ++st_.mailbox_polls;
  syscall(p_.sw.ppe_mbox_status_cycles);
  sync();
  return spes_.at(size_t(spe))->out_mbox.num_available();
}

uint32_t Ppe::mbox_read(int spe) {
  syscall(p_.sw.ppe_mbox_status_cycles);
  sync();
  uint32_t v = spes_.at(size_t(spe))->out_mbox.read();
  core_.advance_to(time_to_cycles(sc_core::sc_time_stamp(), p_.core_mhz));
  return v;
}

void Ppe::mbox_write(int spe, const uint32_t* words, int n) {
  syscall(p_.sw.ppe_mbox_write_cycles);
  sync();
  for (int i = 0; i < n; ++i) spes_.at(size_t(spe))->in_mbox.write(words[i]);
  core_.advance_to(time_to_cycles(sc_core::sc_time_stamp(), p_.core_mhz));
}

PpeStats Ppe::stats() const {
  PpeStats s = st_;
  s.total_cycles = done_ ? done_ : core_.cycle();
  s.core = core_.stats();
  return s;
}

}  // namespace vrw::cellbe
