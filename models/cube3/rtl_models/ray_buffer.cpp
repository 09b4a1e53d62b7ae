#include "models/cube3/rtl_models/ray_buffer.h"

#include <algorithm>
#include <limits>

namespace vrw::rtl::cube3 {

void RayBufferParams::validate(const std::string& who) const {
  if (!is_power_of_two(n) || n < 2) throw param_error(who + ": n must be a power of two");
  if (max_width < 2 || max_width > 8 * n) throw param_error(who + ": ray buffer width must be between 2 and 8n");
  if (slots < 2 || slots > 64) throw param_error(who + ": ray buffer slots must be between 2 and 64");
}

int RayBufferFrame::expected_beams(int prp) const {
  int c = 0;
  for (size_t t = 0; t < tw.size(); ++t) c += (prp + tw[t] >= 0 && prp + tw[t] < volume_rows && int(t) < slices);
  return c;
}

RayBuffers::RayBuffers(sc_core::sc_module_name name, const RayBufferParams& p) : ClockedBlock(name), p_(p) {
  p_.validate(this->name());
  const int depth = ((p_.max_width + p_.n - 1) / p_.n) * p_.n;
  slots_.resize(size_t(p_.slots));
  for (auto& s : slots_) {
    s.mod.assign(size_t(p_.n), std::vector<uint16_t>(size_t(depth), 0));
    s.row_valid.reset(new bool[size_t(p_.n)]());
  }
  top_ = bottom_ = top2_ = bottom2_ = LaneVec<uint16_t>(size_t(p_.n));
  fu_ = fw_ = LaneVec<int32_t>(size_t(p_.n));
  rd_top.initialize(top_);
  rd_bottom.initialize(bottom_);
  rd_top2.initialize(top2_);
  rd_bottom2.initialize(bottom2_);
  rd_fu.initialize(fu_);
  rd_fw.initialize(fw_);
  prow_.assign(size_t(p_.n) * 4 * size_t(p_.n), 0);
  ptag_.assign(size_t(p_.n) * 4, 0);
  pcnt_.assign(size_t(p_.n), 0);
  touched_.assign(size_t(p_.n), 0);
  on_clock(&RayBuffers::tick);
}

void RayBuffers::configure(const RayBufferFrame& f) {
  if (f.width < 2 || f.width > p_.max_width)
    throw param_error(std::string(name()) + ": base-plane width " + std::to_string(f.width) +
                      " does not fit the ray buffer (max " + std::to_string(p_.max_width) + ")");
  if (int(f.tw.size()) != p_.n) throw param_error(std::string(name()) + ": template must have n entries");
  if (f.last_prp <= f.first_prp) throw param_error(std::string(name()) + ": a frame needs at least two PRPs");
  if (f.perspective && int(f.expected.size()) != f.last_prp - f.first_prp + 1)
    throw param_error(std::string(name()) + ": perspective frame needs the beam count of every scanline");
  frame_ = f;
  expected_.clear();
  for (int j = f.first_prp; j <= f.last_prp; ++j)
    expected_.push_back(f.perspective ? f.expected[size_t(j - f.first_prp)] : f.expected_beams(j));
}

bool RayBuffers::complete(int prp) {
  const int e = expected_[size_t(prp - frame_.first_prp)];
  if (frame_.perspective) return pbeams_[size_t(prp - frame_.first_prp)] == e;
  if (e == 0) return true;  // no row of this PRP is inside the volume: it reads as zeros
  const Slot& s = slot_of(prp);
  return s.prp == prp && s.beams == e;
}

void RayBuffers::write_word() {
  const BeamTag tag = bus_tag.read();
  const auto& data = bus_data.read();
  const int pos0 = bus_pos.read(), cnt = bus_count.read(), n = p_.n;
  if (tag.prp < frame_.first_prp || tag.prp > limit_ || tag.row < 0 || tag.row >= n)
    throw Error(kExitInternal,
                std::string(name()) + ": bus word for PRP " + std::to_string(tag.prp) + " outside the granted ring");
  Slot& s = slot_of(tag.prp);
  if (s.prp != tag.prp) {  // first word of a newly granted PRP: the slot was freed and cleared
    s.prp = tag.prp;
    s.beams = 0;
  }
  std::fill(touched_.begin(), touched_.end(), 0);
  for (int l = 0; l < cnt; ++l) {
    const int p = pos0 + l;
    const int u = tag.reverse ? frame_.volume_cols - 1 - p : p;
    if (u < 0 || u >= frame_.volume_cols) continue;  // CFB padding beyond the data
    const int c = tag.shift + u;
    if (c < 0 || c >= frame_.width)
      throw Error(kExitInternal, std::string(name()) + ": beam column outside the buffer");
    const int k = module_of(c, tag.row);
    if (touched_[size_t(k)]++) ++stats_.write_conflicts;
    s.mod[size_t(k)][size_t(address_of(c, tag.row))] = data[size_t(l)];
  }
  s.row_valid[size_t(tag.row)] = true;
  ++stats_.words_written;
  stats_.voxels_written += uint64_t(cnt);
  if (pos0 + cnt >= n) ++s.beams;
}

void RayBuffers::write_word_perspective() {
  const BeamTag tag = bus_tag.read();
  const auto& data = bus_data.read();
  const int pos0 = bus_pos.read(), cnt = bus_count.read(), n = p_.n;
  if (tag.prp < frame_.first_prp || tag.prp > limit_ || tag.row < 0 || tag.row >= n)
    throw Error(kExitInternal,
                std::string(name()) + ": bus word for scanline " + std::to_string(tag.prp) + " outside the credit");
  const size_t t = size_t(tag.row);
  if (pos0 == 0) {  // a new beam takes the slice's next row register
    pq_ = pcnt_[t]++ & 3;
    ptag_[t * 4 + size_t(pq_)] = tag.wrow;
  }
  uint16_t* row = &prow_[(t * 4 + size_t(pq_)) * size_t(n)];
  for (int l = 0; l < cnt; ++l) {
    const int p = pos0 + l;
    const int u = tag.reverse ? frame_.volume_cols - 1 - p : p;
    if (u >= 0 && u < frame_.volume_cols) row[u] = data[size_t(l)];
  }
  ++stats_.words_written;
  stats_.voxels_written += uint64_t(cnt);
  if (pos0 + cnt >= n) ++pbeams_[size_t(tag.prp - frame_.first_prp)];
}

const uint16_t* RayBuffers::prow(int t, int64_t r) const {
  for (size_t q = 0; q < 4; ++q)
    if (ptag_[size_t(t) * 4 + q] == r) return &prow_[(size_t(t) * 4 + q) * size_t(p_.n)];
  return nullptr;
}

void RayBuffers::read_perspective(int plane, int col) {
  const int n = p_.n, F = frame_.F, ws = F - frame_.W;
  const int64_t one = int64_t(1) << F, mask = one - 1;
  const int64_t a = int64_t(frame_.col0) + col - 1, b = plane;  // column 0 is the reader's bubble
  const int64_t DUa = frame_.DU0 + ((a * frame_.KAP) >> 16), DWb = frame_.DW0 + ((b * frame_.KAP) >> 16);
  auto at = [&](const uint16_t* row, int64_t i) -> uint16_t {
    return row && i >= 0 && i < frame_.volume_cols ? row[i] : uint16_t(0);
  };
  for (int t = 0; t < n; ++t) {
    const int64_t U = a * one + int64_t(t) * DUa, Wp = b * one + int64_t(t) * DWb;
    const int64_t i = U >> F, r = Wp >> F;
    const uint16_t* top = r >= 0 && r < frame_.volume_rows ? prow(t, r) : nullptr;
    const uint16_t* bot = r + 1 >= 0 && r + 1 < frame_.volume_rows ? prow(t, r + 1) : nullptr;
    const size_t l = size_t(t);
    top_[l] = at(top, i), top2_[l] = at(top, i + 1);
    bottom_[l] = at(bot, i), bottom2_[l] = at(bot, i + 1);
    fu_[l] = int32_t((U & mask) >> ws), fw_[l] = int32_t((Wp & mask) >> ws);
  }
}

void RayBuffers::read_column(const Slot& s, int col, LaneVec<uint16_t>& out) {
  const int n = p_.n;
  std::fill(touched_.begin(), touched_.end(), 0);
  const int a = (col / n) * n;
  // Module k holds row t = (k - col) mod n of this column: read all modules at
  // once, then rotate by col mod n into ray order.
  for (int k = 0; k < n; ++k) {
    const int t = (k - col) & (n - 1);
    if (touched_[size_t(k)]++) ++stats_.read_conflicts;
    out[size_t(t)] = s.row_valid[size_t(t)] ? s.mod[size_t(k)][size_t(a + t)] : uint16_t(0);
  }
}

void RayBuffers::tick() {
  if (rst.read()) {
    running_ = false;
    rd_valid.write(false);
    rd_done.write(false);
    wr_limit.write(-(1 << 30));
    return;
  }
  if (start.read() && !running_) {
    running_ = true;
    rd_prp_ = frame_.first_prp;
    rd_c_ = 0;
    limit_ = frame_.first_prp + (frame_.perspective ? 1 : p_.slots - 1);
    std::fill(ptag_.begin(), ptag_.end(), std::numeric_limits<int64_t>::min());
    std::fill(pcnt_.begin(), pcnt_.end(), 0);
    pbeams_.assign(expected_.size(), 0);
    for (auto& s : slots_) {
      s.prp = -(1 << 30);
      s.beams = 0;
      std::fill(s.row_valid.get(), s.row_valid.get() + p_.n, false);
    }
    rd_done.write(false);
  }
  if (bus_valid.read()) {
    if (bus_tag.read().discard) {
      ++stats_.words_discarded;
      stats_.voxels_discarded += uint64_t(bus_count.read());
    } else if (running_) {
      if (frame_.perspective)
        write_word_perspective();
      else
        write_word();
    }
  }
  bool out = false;
  if (running_ && rd_prp_ < frame_.last_prp) {
    if (frame_.perspective ? complete(rd_prp_) : complete(rd_prp_) && complete(rd_prp_ + 1)) {
      if (frame_.perspective) {
        read_perspective(rd_prp_, rd_c_);
        rd_top2.write(top2_);
        rd_bottom2.write(bottom2_);
        rd_fu.write(fu_);
        rd_fw.write(fw_);
      } else {
        read_column(slot_of(rd_prp_), rd_c_, top_);
        read_column(slot_of(rd_prp_ + 1), rd_c_, bottom_);
      }
      rd_top.write(top_);
      rd_bottom.write(bottom_);
      rd_plane.write(rd_prp_);
      rd_col.write(rd_c_);
      out = true;
      ++stats_.rays_read;
      if (++rd_c_ == frame_.width) {
        // PRP rd_prp_ is no longer needed: free its slot for PRP rd_prp_ + slots.
        Slot& s = slot_of(rd_prp_);
        std::fill(s.row_valid.get(), s.row_valid.get() + p_.n, false);
        s.prp = -(1 << 30);
        s.beams = 0;
        rd_c_ = 0;
        ++rd_prp_;
        ++limit_;
        if (rd_prp_ == frame_.last_prp) {
          running_ = false;
          rd_done.write(true);
        }
      }
    } else {
      ++stats_.read_waits;
    }
  }
  rd_valid.write(out);
  wr_limit.write(running_ ? limit_ : -(1 << 30));
}

void RayBuffers::trace(vrw::sc::VcdTrace& tf) const {
  const std::string n = name();
  tf.trace(start, n + ".start");
  tf.trace(wr_limit, n + ".wr_limit");
  tf.trace(rd_valid, n + ".rd_valid");
  tf.trace(rd_plane, n + ".rd_plane");
  tf.trace(rd_col, n + ".rd_col");
  trace_lanes(tf, top_, n + ".rd_top");
  trace_lanes(tf, bottom_, n + ".rd_bottom");
  tf.trace(rd_done, n + ".rd_done");
}

}  // namespace vrw::rtl::cube3
