#include "models/vogue/rtl_models/volumem.h"

#include <algorithm>

#include "rtl_models/common/params.h"

namespace vrw::rtl::vogue {

const char* to_string(BankMapping m) { return m == BankMapping::kParity ? "parity" : "naive"; }

BankMapping bank_mapping_from_string(const std::string& s) {
  if (s == "parity") return BankMapping::kParity;
  if (s == "naive") return BankMapping::kNaive;
  throw param_error("vogue.VoluMem: mapping '" + s + "' must be parity or naive");
}

size_t VoluMemParams::words_per_bank() const {
  if (mapping == BankMapping::kParity)
    return size_t((dims[0] + 1) / 2) * size_t((dims[1] + 1) / 2) * size_t((dims[2] + 1) / 2);
  return (size_t(dims[0]) * size_t(dims[1]) * size_t(dims[2]) + 7) / 8;
}

void VoluMemParams::validate(const std::string& who) const {
  for (int a = 0; a < 3; ++a) check_range(who, std::string("volume dim ") + "xyz"[a], dims[size_t(a)], 1, 1 << 14);
  check_range(who, "bank cycle", bank_cycle, 1, 64);
  if (capacity_bytes == 0) throw param_error(who + ": capacity 0 bytes must be positive");
  const uint64_t need = uint64_t(words_per_bank()) * 8 * 2;
  if (need > capacity_bytes)
    throw param_error(who + ": volume " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
                      std::to_string(dims[2]) + " needs " + std::to_string(need) + " bytes, more than the capacity " +
                      std::to_string(capacity_bytes) + " bytes");
}

void volumem_map(const VoluMemParams& p, int x, int y, int z, int& bank, size_t& word) {
  if (p.mapping == BankMapping::kParity) {
    bank = (x & 1) | ((y & 1) << 1) | ((z & 1) << 2);
    word =
        size_t(x >> 1) + size_t((p.dims[0] + 1) / 2) * (size_t(y >> 1) + size_t((p.dims[1] + 1) / 2) * size_t(z >> 1));
  } else {
    const size_t i = size_t(x) + size_t(p.dims[0]) * (size_t(y) + size_t(p.dims[1]) * size_t(z));
    bank = int(i & 7);
    word = i >> 3;
  }
}

VoluMem::VoluMem(sc_core::sc_module_name name, const VoluMemParams& p) : ClockedBlock(name), p_(p) {
  p_.validate(this->name());
  mem_ = tlmc::BankedStorage<uint16_t>(std::string(this->name()), 8, p_.words_per_bank());
  on_clock(&VoluMem::tick);
}

namespace {
void check_voxel(const VoluMemParams& p, int x, int y, int z, const char* who) {
  if (x < 0 || y < 0 || z < 0 || x >= p.dims[0] || y >= p.dims[1] || z >= p.dims[2])
    throw param_error(std::string(who) + ": voxel (" + std::to_string(x) + "," + std::to_string(y) + "," +
                      std::to_string(z) + ") outside the volume");
}
}  // namespace

void VoluMem::host_write(int x, int y, int z, uint16_t v) {
  check_voxel(p_, x, y, z, name());
  int b;
  size_t w;
  volumem_map(p_, x, y, z, b, w);
  mem_.write(size_t(b), w, v);
  ++stats_.host_writes;
}

uint16_t VoluMem::host_read(int x, int y, int z) {
  check_voxel(p_, x, y, z, name());
  int b;
  size_t w;
  volumem_map(p_, x, y, z, b, w);
  ++stats_.host_reads;
  return mem_.read(size_t(b), w);
}

void VoluMem::start_access(const AccessReq& r) {
  int per_bank[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::fill(bank_en_, bank_en_ + 8, false);
  for (int n = 0; n < 8; ++n) {
    const int x = r.x[n], y = r.y[n], z = r.z[n];
    if (x < 0 || y < 0 || z < 0 || x >= p_.dims[0] || y >= p_.dims[1] || z >= p_.dims[2]) {
      pending_.v[n] = 0;
      ++stats_.zero_lanes;
      continue;
    }
    int b;
    size_t w;
    volumem_map(p_, x, y, z, b, w);
    if (per_bank[b]++ > 0) ++stats_.bank_conflicts[size_t(b)];
    ++stats_.bank_reads[size_t(b)];
    pending_.v[n] = mem_.at(size_t(b), w);
    bank_en_[b] = true;
    bank_addr_[b] = uint32_t(w);
    bank_data_[b] = pending_.v[n];
  }
  const int most = std::max(1, *std::max_element(per_bank, per_bank + 8));
  pending_.access = r.access;
  pending_.tag = r.tag;
  remaining_ = most * p_.bank_cycle;
  ++stats_.accesses;
  stats_.busy_cycles += uint64_t(remaining_);
  stats_.conflict_cycles += uint64_t((most - 1) * p_.bank_cycle);
}

void VoluMem::tick() {
  if (rst.read()) {
    remaining_ = 0;
    req_ready.write(false);
    out_valid.write(false);
    return;
  }
  bool out_now = false;
  if (remaining_ > 0 && --remaining_ == 0) {
    out_now = true;
    out.write(pending_);  // before a new access overwrites the register
  }
  if (remaining_ == 0) std::fill(bank_en_, bank_en_ + 8, false);
  if (req_valid.read() && req_ready.read()) start_access(req.read());
  out_valid.write(out_now);
  req_ready.write(remaining_ <= 1);
}

void VoluMem::trace(vrw::sc::VcdTrace& tf, int bank) const {
  const std::string n = name();
  tf.trace(req_valid, n + ".req_valid");
  tf.trace(req_ready, n + ".req_ready");
  tf.trace(out_valid, n + ".out_valid");
  if (!tf.file()) return;
  sc_trace(tf.file(), pending_, n + ".data");  // the access register
  if (bank >= 0 && bank < 8) {
    const std::string b = n + ".bank" + std::to_string(bank);
    sc_core::sc_trace(tf.file(), bank_en_[bank], b + ".en");
    sc_core::sc_trace(tf.file(), bank_addr_[bank], b + ".addr");
    sc_core::sc_trace(tf.file(), bank_data_[bank], b + ".data");
  }
}

}  // namespace vrw::rtl::vogue
