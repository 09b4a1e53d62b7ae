// Latencies of Cube-3's pin-level blocks in bus clocks, in one place: the blocks are built with
// them and the loosely-timed model (tlm/timing_model.h) adds them up instead of simulating each
// clock, so the two cannot drift apart. The RTL-vs-TLM tests check the sums (equal cycles).
#pragma once

namespace vrw::rtl::cube3::latency {

// The sequencer drives its first beam request at edge 1 after the start edge; the CFB accepts
// it at edge 2 (registered ready).
constexpr int kFirstRequestEdge = 1;
constexpr int kCfbAcceptEdge = kFirstRequestEdge + 1;
// Beams in flight between the CFB and the ray buffers: the CFB's two-entry output register and
// the Fast Bus's two latches. A CFB access cannot start before the beam four back has started
// its bus transfer.
constexpr int kCfbOutputEntries = 2;
constexpr int kBusLatchEntries = 2;
constexpr int kBeamsInFlight = kCfbOutputEntries + kBusLatchEntries;
// The ray buffers see the start pulse at edge 1: no column is read before it (a perspective
// frame's first scanline may have no beam to wait for).
constexpr int kReaderFirstEdge = 1;
// The reader takes a PRP pair in R columns plus one cycle to switch pairs; a slot is granted to
// the bus again one cycle after the reader freed it.
constexpr int kReaderPairOverhead = 1;
constexpr int kCreditLatency = 1;
// RPC: three sweeps of L = log2 n tree levels, plus its input and output registers (rpc.h).
constexpr int rpc_latency(int L) { return 3 * L + 2; }
// After the last column leaves the ray buffers: the TRILIN, ABC and Shader output registers,
// the RPC, and the base-plane write.
constexpr int kLaneStageRegisters = 3;
constexpr int kPixelWrite = 1;
constexpr int frame_tail(int L) { return kLaneStageRegisters + rpc_latency(L) + kPixelWrite; }

}  // namespace vrw::rtl::cube3::latency
