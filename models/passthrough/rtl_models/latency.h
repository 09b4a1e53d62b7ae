// Latencies of the skeleton's pin-level blocks, shared with its loosely-timed twin.
#pragma once

namespace vrw::rtl::passthrough::latency {

constexpr int kReaderFirstEdge = 1;  // the reader drives its first word one edge after start
constexpr int kScalerRegisters = 1;  // the scaler's output register
constexpr int kWriterLatency = 1;    // the output memory write
constexpr int frame_tail() { return kScalerRegisters + kWriterLatency; }

}  // namespace vrw::rtl::passthrough::latency
