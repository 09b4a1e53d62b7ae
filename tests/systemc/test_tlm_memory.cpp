// TLM memory: blocking transport moves data and annotates latency + beats;
// out-of-range access is an address error; DMI gives the same bytes; a
// quantum keeper advances simulated time; invalid parameters are rejected.
#include <gtest/gtest.h>

#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/tlm_quantumkeeper.h>

#include "reference/error.h"
#include "testbench/common/sc_support.h"
#include "tlm/common/memory.h"

using namespace sc_core;

namespace {

SC_MODULE(Initiator) {
  tlm_utils::simple_initiator_socket<Initiator> socket{"socket"};
  sc_time elapsed;
  bool ok = true;
  tlm::tlm_response_status oob = tlm::TLM_OK_RESPONSE;
  bool dmi_ok = false;
  SC_CTOR(Initiator) { SC_THREAD(run); }
  tlm::tlm_response_status access(tlm::tlm_command cmd, uint64_t addr, uint8_t * p, unsigned len, sc_time& d) {
    tlm::tlm_generic_payload tx;
    tx.set_command(cmd);
    tx.set_address(addr);
    tx.set_data_ptr(p);
    tx.set_data_length(len);
    tx.set_streaming_width(len);
    tx.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
    socket->b_transport(tx, d);
    return tx.get_response_status();
  }
  void run() {
    tlm_utils::tlm_quantumkeeper qk;
    tlm_utils::tlm_quantumkeeper::set_global_quantum(sc_time(1, SC_US));
    qk.reset();
    uint8_t buf[64];
    for (int i = 0; i < 64; ++i) buf[i] = uint8_t(i * 3);
    for (int r = 0; r < 100; ++r) {
      sc_time d = qk.get_local_time();
      ok &= access(tlm::TLM_WRITE_COMMAND, uint64_t(r) * 64, buf, 64, d) == tlm::TLM_OK_RESPONSE;
      qk.set(d);
      if (qk.need_sync()) qk.sync();
    }
    uint8_t back[64] = {};
    sc_time d = qk.get_local_time();
    ok &= access(tlm::TLM_READ_COMMAND, 99 * 64, back, 64, d) == tlm::TLM_OK_RESPONSE;
    qk.set(d);
    for (int i = 0; i < 64; ++i) ok &= back[i] == buf[i];
    sc_time d2 = SC_ZERO_TIME;
    oob = access(tlm::TLM_READ_COMMAND, (1 << 16) - 8, back, 64, d2);
    tlm::tlm_generic_payload tx;
    tlm::tlm_dmi dmi;
    tx.set_address(0);
    tx.set_command(tlm::TLM_READ_COMMAND);
    if (socket->get_direct_mem_ptr(tx, dmi)) dmi_ok = dmi.get_dmi_ptr()[5] == buf[5];
    qk.sync();
    elapsed = sc_time_stamp();
  }
};

}  // namespace

TEST(TlmMemory, TransportTimingDmiAndErrors) {
  vrw::sc::claim_elaboration("TlmMemory test");
  vrw::tlmc::MemoryParams mp;
  mp.size_bytes = 1 << 16;
  mp.clock = sc_time(10, SC_NS);
  mp.read_latency = 2;
  mp.write_latency = 1;
  mp.bytes_per_cycle = 8;
  vrw::tlmc::Memory mem("mem", mp);
  Initiator ini("ini");
  ini.socket.bind(mem.socket);
  sc_start();
  EXPECT_TRUE(ini.ok);
  EXPECT_EQ(ini.oob, tlm::TLM_ADDRESS_ERROR_RESPONSE);
  EXPECT_TRUE(ini.dmi_ok);
  EXPECT_EQ(mem.stats().writes, 100u);
  EXPECT_EQ(mem.stats().bytes_written, 6400u);
  EXPECT_EQ(mem.stats().errors, 1u);
  // 100 writes of (1 + 8 beats) cycles and one read of (2 + 8) cycles, 10 ns each.
  EXPECT_EQ(ini.elapsed, sc_time(100 * 9 * 10 + 10 * 10, SC_NS));
}

TEST(TlmMemory, InvalidParametersAreRejected) {
  vrw::sc::claim_elaboration("TlmMemory params test");
  vrw::tlmc::MemoryParams mp;
  mp.bytes_per_cycle = 0;
  EXPECT_THROW(vrw::tlmc::Memory("bad", mp), vrw::Error);
}

TEST(ScSupport, SystemCErrorsBecomeExceptions) { EXPECT_THROW(SC_REPORT_ERROR("vrw/test", "deliberate"), vrw::Error); }
