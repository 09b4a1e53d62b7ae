// The pipeline latencies of one VIRIM module, in clocks, as the pin-level blocks are built
// (every handshake is registered: a block sees at edge e+1 what its neighbour wrote at edge e).
// The loosely-timed module (tlm/module_model.h) adds these up instead of clocking the blocks;
// the DRAM costs are dram:: (dram_banks.h), the DSP costs dsp:: (dsp_array.h), the image
// transfer MasterCpu::transfer_cycles.
#pragma once

namespace vrw::rtl::virim::latency {
// Start edge 0 -> the address generator loads its position registers (edge 1) and queues the
// first location (edge 2) -> the memory accepts it at edge 3.
constexpr long long kFirstAccept = 3;
// A location whose read completes at edge e is in the memory's output register at e; the
// density LUT, weight memory, interpolator and Sobel take one edge each and the bus takes
// the word at e + 5.
constexpr long long kMemToBus = 5;
// The bus hands its word to the FIFO one edge later; the DSP takes it one edge after that.
constexpr long long kBusToFifo = 1, kFifoToDsp = 1;
// Locations between the memory's input and the bus's output when the bus waits on a full
// FIFO: the memory's read and its output register, two-entry output registers of the LUT,
// weight memory, interpolator, Sobel and bus (the memory stops accepting when they are full).
constexpr int kInFlight = 12;
// After the last DSP's last element: done one edge before it would be ready again, the master
// CPU sees it one edge later, and the machine's control one edge after the transfer.
constexpr long long kDoneToMaster = 1, kMasterToControl = 1;
}  // namespace vrw::rtl::virim::latency
