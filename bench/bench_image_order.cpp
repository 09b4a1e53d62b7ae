// Samples per second of the golden image-order caster: float and
// bit-accurate, the three gradient modes, on bonsai 256^3 (when the shared
// data is present) and Marschner-Lobb 128^3, 512x512, both cores.
//   build/bench_image_order --benchmark_filter=Bonsai
#include <benchmark/benchmark.h>

#include <memory>

#include "reference/generators.h"
#include "reference/image_order.h"
#include "reference/volume_io.h"

using namespace vrw;

namespace {

const Volume& bonsai() {
  static std::unique_ptr<Volume> v;
  if (!v)
    v = std::make_unique<Volume>(load_volume(std::string(VRW_DATA_DIR) + "/regular/bonsai_256x256x256_uint8.nhdr"));
  return *v;
}
const Volume& ml() {
  static const Volume v = make_marschner_lobb(128);
  return v;
}

void run(benchmark::State& state, const Volume& vol, const char* tf, bool shading, bool fixed) {
  RenderParams p;
  p.view.width = p.view.height = 512;
  p.tf = TransferFunction::preset(tf);
  p.shading = shading;
  p.gradient = GradientMode(state.range(0));
  p.bit_accurate = fixed;
  long long samples = 0;
  VolumeAccel accel;  // per-volume data kept across frames
  for (auto _ : state) {
    RenderStats st;
    benchmark::DoNotOptimize(render_image_order(vol, p, &st, &accel));
    samples += st.samples;
  }
  state.counters["samples_per_second"] = benchmark::Counter(double(samples), benchmark::Counter::kIsRate);
  state.SetLabel(to_string(p.gradient));
}

void BM_BonsaiShaded(benchmark::State& s) { run(s, bonsai(), "ramp", true, false); }
void BM_BonsaiUnshaded(benchmark::State& s) { run(s, bonsai(), "ramp", false, false); }
void BM_BonsaiBitAccurate(benchmark::State& s) { run(s, bonsai(), "ramp", true, true); }
void BM_MarschnerLobb(benchmark::State& s) { run(s, ml(), "ml", true, false); }

}  // namespace

BENCHMARK(BM_BonsaiShaded)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BonsaiUnshaded)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BonsaiBitAccurate)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MarschnerLobb)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
