// What Cube-3's lane stages (TRILIN, ABC, Shader) trace alike: the valid input, the
// valid/plane/ray output and the name prefix of the one lane whose registers go into the VCD.
#pragma once
#include <string>

#include "testbench/common/sc_support.h"

namespace vrw::rtl::cube3 {

// Traces the shared ports of `stage`; clamps `lane` into 0..n-1 into `traced`; returns the
// traced lane's name prefix ("cube3.TRILIN.lane3").
template <typename Stage>
std::string trace_lane_stage(vrw::sc::VcdTrace& tf, const Stage& stage, int lane, int n, int& traced) {
  const std::string name = stage.name();
  traced = lane >= 0 && lane < n ? lane : 0;
  tf.trace(stage.in_valid, name + ".in_valid");
  tf.trace(stage.out_valid, name + ".out_valid");
  tf.trace(stage.out_plane, name + ".out_plane");
  tf.trace(stage.out_ray, name + ".out_ray");
  return name + ".lane" + std::to_string(traced);
}

}  // namespace vrw::rtl::cube3
