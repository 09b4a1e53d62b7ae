#include "models/cube3/rtl_models/cfb.h"

#include <algorithm>

namespace vrw::rtl::cube3 {

const char* to_string(CfbMapping m) { return m == CfbMapping::kSkewed ? "skewed" : "naive"; }

CfbMapping cfb_mapping_from_string(const std::string& s) {
  if (s == "skewed") return CfbMapping::kSkewed;
  if (s == "naive") return CfbMapping::kNaive;
  throw param_error("CFB mapping must be skewed or naive, not '" + s + "'");
}

void CfbParams::validate(const std::string& who) const {
  if (!is_power_of_two(n) || n < 4 || n > 512)
    throw param_error(who + ": n = " + std::to_string(n) + " must be a power of two from 4 to 512");
}

namespace {
const CfbParams& validated(const CfbParams& p, const char* who) {
  p.validate(who);
  return p;
}
}  // namespace

CFB::CFB(sc_core::sc_module_name name, const CfbParams& p)
    : ClockedBlock(name), p_(validated(p, this->name())), mem_(this->name(), p.n, p.mapping) {
  const int n = p_.n;
  pending_.assign(size_t(n), {});
  for (auto& q : pending_) q.reserve(size_t(n));
  served_.assign(size_t(n), 0);
  assembly_ = LaneVec<uint16_t>(size_t(n));
  mod_en_.reset(new bool[size_t(n)]());
  mod_addr_.assign(size_t(n), 0);
  mod_data_.assign(size_t(n), 0);
  outq_ = decltype(outq_)({LaneVec<uint16_t>(size_t(n)), BeamTag{}});
  beam.initialize(LaneVec<uint16_t>(size_t(n)));
  on_clock(&CFB::tick);
}

void CFB::map(int x, int y, int z, int& module, int& address) const { mem_.map(x, y, z, module, address); }

void CFB::unmap(int module, int address, int& x, int& y, int& z) const {
  const int n = p_.n;
  x = address % n;
  y = address / n;
  z = p_.mapping == CfbMapping::kSkewed ? ((module - x - y) % n + n) % n : module;
}

namespace {
void check_coord(int v, int n, const char* what) {
  if (v < 0 || v >= n)
    throw param_error(std::string("CFB host port: ") + what + " = " + std::to_string(v) + " outside 0.." +
                      std::to_string(n - 1));
}
}  // namespace

void CFB::host_write(int x, int y, int z, uint16_t v) {
  check_coord(x, p_.n, "x"), check_coord(y, p_.n, "y"), check_coord(z, p_.n, "z");
  int k, a;
  map(x, y, z, k, a);
  mem_.write(k, a, v);
  ++stats_.host_writes;
}

uint16_t CFB::host_read(int x, int y, int z) {
  check_coord(x, p_.n, "x"), check_coord(y, p_.n, "y"), check_coord(z, p_.n, "z");
  int k, a;
  map(x, y, z, k, a);
  ++stats_.host_reads;
  return mem_.read(k, a);
}

void CFB::host_write_module(int module, int address, uint16_t v) {
  check_coord(module, p_.n, "module");
  check_coord(address, p_.n * p_.n, "address");
  mem_.write(module, address, v);
  ++stats_.host_writes;
}

uint16_t CFB::host_read_module(int module, int address) {
  check_coord(module, p_.n, "module");
  check_coord(address, p_.n * p_.n, "address");
  ++stats_.host_reads;
  return mem_.read(module, address);
}

void CFB::start_access() {
  const int n = p_.n;
  cur_axis_ = req_axis.read();
  cur_c0_ = req_c0.read();
  cur_c1_ = req_c1.read();
  cur_tag_ = req_tag.read();
  if (cur_axis_ < 0 || cur_axis_ > 2 || cur_c0_ < 0 || cur_c0_ >= n || cur_c1_ < 0 || cur_c1_ >= n)
    throw Error(kExitInternal, std::string(name()) + ": beam request outside the CFB (axis " +
                                   std::to_string(cur_axis_) + ", " + std::to_string(cur_c0_) + ", " +
                                   std::to_string(cur_c1_) + ")");
  for (auto& q : pending_) q.clear();
  std::fill(served_.begin(), served_.end(), 0);
  // Address generation: every module gets the beam positions it holds.
  int distinct = 0, most = 0;
  for (int pos = 0; pos < n; ++pos) {
    int k, a;
    mem_.beam_map(cur_axis_, cur_c0_, cur_c1_, pos, k, a);
    auto& q = pending_[size_t(k)];
    if (q.empty()) ++distinct;
    q.push_back(pos);
    most = std::max(most, int(q.size()));
  }
  ++stats_.beams[size_t(cur_axis_)];
  stats_.conflicts[size_t(cur_axis_)] += uint64_t(n - distinct);
  stats_.conflict_cycles[size_t(cur_axis_)] += uint64_t(most - 1);
  servicing_ = true;
}

void CFB::serve_cycle() {
  const int n = p_.n;
  bool left = false;
  ++stats_.busy_cycles;
  for (int k = 0; k < n; ++k) {
    auto& q = pending_[size_t(k)];
    int& s = served_[size_t(k)];
    if (s < int(q.size())) {
      const int pos = q[size_t(s)];
      int kk, a;
      mem_.beam_map(cur_axis_, cur_c0_, cur_c1_, pos, kk, a);
      mod_en_[size_t(k)] = true;
      mod_addr_[size_t(k)] = a;
      mod_data_[size_t(k)] = mem_.word(k, a);
      // De-skew network: module k's word goes to beam position pos (a rotation
      // by the sum of the fixed coordinates for the skewed mapping).
      assembly_[size_t(pos)] = mod_data_[size_t(k)];
      ++s;
      if (s < int(q.size())) left = true;
    } else {
      mod_en_[size_t(k)] = false;
    }
  }
  if (!left) servicing_ = false;
}

void CFB::tick() {
  if (rst.read()) {
    servicing_ = false;
    outq_.clear();
    std::fill(mod_en_.get(), mod_en_.get() + p_.n, false);
    req_ready.write(false);
    beam_valid.write(false);
    return;
  }
  // The bus took the head beam at this edge.
  if (!outq_.empty() && beam_valid.read() && beam_ready.read()) outq_.pop();
  bool finished_now = false;
  if (servicing_) {
    serve_cycle();
    finished_now = !servicing_;
  } else if (req_valid.read() && req_ready.read()) {
    start_access();
    serve_cycle();
    finished_now = !servicing_;
  } else {
    std::fill(mod_en_.get(), mod_en_.get() + p_.n, false);
  }
  if (finished_now) {
    // ready was only offered with room in the output register.
    TaggedBeam& slot = outq_.back_slot();  // copy into the slot's storage: no allocation per beam
    slot.beam = assembly_;
    slot.tag = cur_tag_;
    outq_.push();
  }
  if (outq_.full()) ++stats_.output_stalls;
  // Ready for a new request when no access is running and an output slot is
  // free even if the bus takes nothing at the next edge.
  req_ready.write(!servicing_ && !outq_.full());
  beam_valid.write(!outq_.empty());
  if (!outq_.empty()) {
    beam.write(outq_.front().beam);
    beam_tag.write(outq_.front().tag);
  }
}

void CFB::trace(vrw::sc::VcdTrace& tf, int module) const {
  const std::string n = name();
  tf.trace(req_valid, n + ".req_valid");
  tf.trace(req_ready, n + ".req_ready");
  tf.trace(req_axis, n + ".req_axis");
  tf.trace(req_c0, n + ".req_c0");
  tf.trace(req_c1, n + ".req_c1");
  tf.trace(beam_valid, n + ".beam_valid");
  tf.trace(beam_ready, n + ".beam_ready");
  tf.trace(beam_tag, n + ".beam_tag");
  trace_lanes(tf, assembly_, n + ".beam");  // the de-skew network's output
  if (module >= 0 && module < p_.n) {
    const std::string m = n + ".module" + std::to_string(module);
    tf.trace(mod_en_[size_t(module)], m + ".en");
    tf.trace(mod_addr_[size_t(module)], m + ".addr");
    tf.trace(mod_data_[size_t(module)], m + ".data");
  }
}

}  // namespace vrw::rtl::cube3
