// The tag that travels with a beam through Cube-3's CFB, Fast Bus and ray buffers.
#pragma once
#include <ostream>
#include <string>
#include <systemc>

#include "rtl_models/common/lanes.h"

namespace vrw::rtl::cube3 {

// What travels with a beam from the sequencer through the CFB and the Fast Bus
// to the ray buffers: which PRP and which row (slice) of its 2D buffer, the
// template shift that aligns the beam's discrete rays with the buffer columns,
// and whether it is the PRP's last beam.
struct BeamTag {
  int prp = 0;           // PRP (base-plane scanline) index, may be negative at the border of the base plane
  int row = 0;           // slice along the major axis = row of the ray buffer = TRILIN lane
  int shift = 0;         // ray-buffer column of traversal u = 0 (aligns the beam with the discrete rays)
  bool reverse = false;  // the traversal u axis runs against the volume axis: beam position p is u = n-1-p
  bool last = false;
  // A beam of the whole-CFB sweep that no PRP of the frame uses (fetch region cfb): it crosses the
  // Fast Bus without a ray-buffer slot (no credit needed) and the ray buffers drop it.
  bool discard = false;
  int wrow = 0;  // the beam's row w in traversal coordinates (perspective: the ray buffers look rows up by it)
  bool operator==(const BeamTag& o) const {
    return prp == o.prp && row == o.row && shift == o.shift && reverse == o.reverse && last == o.last &&
           discard == o.discard && wrow == o.wrow;
  }
};
inline std::ostream& operator<<(std::ostream& os, const BeamTag& t) {
  return os << "{prp " << t.prp << " row " << t.row << " shift " << t.shift << (t.reverse ? " rev" : "")
            << (t.last ? " last" : "") << (t.discard ? " discard}" : "}");
}
inline void sc_trace(sc_core::sc_trace_file* tf, const BeamTag& t, const std::string& name) {
  sc_core::sc_trace(tf, t.prp, name + ".prp");
  sc_core::sc_trace(tf, t.row, name + ".row");
  sc_core::sc_trace(tf, t.shift, name + ".shift");
  sc_core::sc_trace(tf, t.reverse, name + ".reverse");
  sc_core::sc_trace(tf, t.last, name + ".last");
  sc_core::sc_trace(tf, t.discard, name + ".discard");
  sc_core::sc_trace(tf, t.wrow, name + ".wrow");
}

// A beam with its tag, as the CFB's output register and the Fast Bus latches hold it.
struct TaggedBeam {
  LaneVec<uint16_t> beam;
  BeamTag tag;
};

}  // namespace vrw::rtl::cube3
