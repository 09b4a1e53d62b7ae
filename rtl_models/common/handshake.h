// A valid/ready channel as one signal bundle: the three signals between a producer's output
// ports and a consumer's input ports, bound in one call and traced in one call. A transfer
// happens at a rising edge where valid and ready were both high (docs/model-pattern.md).
//
//   Handshake<uint16_t> link{"link"};
//   link.bind(producer.out_valid, producer.out_ready, producer.out_data);
//   link.trace(vcd, "top.link");
#pragma once
#include <string>
#include <systemc>

#include "testbench/common/sc_support.h"

namespace vrw::rtl {

template <typename T>
struct Handshake {
  sc_core::sc_signal<bool> valid, ready;
  sc_core::sc_signal<T> data;
  explicit Handshake(const std::string& name)
      : valid((name + "_valid").c_str()), ready((name + "_ready").c_str()), data((name + "_data").c_str()) {}
  // Binds the producer side (valid and data out, ready in).
  template <typename V, typename R, typename D>
  void bind_producer(V& valid_out, R& ready_in, D& data_out) {
    valid_out(valid), ready_in(ready), data_out(data);
  }
  // Binds the consumer side (valid and data in, ready out).
  template <typename V, typename R, typename D>
  void bind_consumer(V& valid_in, R& ready_out, D& data_in) {
    valid_in(valid), ready_out(ready), data_in(data);
  }
  bool fires() const { return valid.read() && ready.read(); }
  void trace(vrw::sc::VcdTrace& tf, const std::string& name) const {
    tf.trace(valid, name + ".valid");
    tf.trace(ready, name + ".ready");
    tf.trace(data, name + ".data");
  }
};

}  // namespace vrw::rtl
