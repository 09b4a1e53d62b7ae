// vrw kit-passthrough (hidden): the skeleton model end to end through the kit's CLI pieces.
// It renders nothing: the "image" is a generated ramp scaled by the Scaler.
#include "app/model_cli.h"
#include "app/registry.h"
#include "models/passthrough/testbench/bench.h"

namespace vrw::cli {

namespace {
struct PassthroughCmd {
  ModelOutputOptions out;
  bench::passthrough::PassthroughOptions opt;
  int width = 64, height = 16;
  int run() {
    out.check_writable_outputs({"image"});
    opt.vcd = out.vcd_stem();
    std::vector<uint16_t> in(size_t(width) * size_t(height));
    for (size_t i = 0; i < in.size(); ++i) in[i] = uint16_t((i * 977) & 0x7fff);
    auto r = bench::passthrough::run_passthrough(in, width, height, opt);
    if (out.check) r.run.golden = bench::passthrough::check_against_golden(in, width, height, opt, r);
    return finish(r.run, out);
  }
};
}  // namespace

void register_passthrough(CLI::App& root, std::vector<Command>& out) {
  auto cmd = std::make_shared<PassthroughCmd>();
  CLI::App* app = root.add_subcommand("kit-passthrough", "The model kit's skeleton model (for the kit's tests)");
  app->group("");  // hidden from vrw --help: it is the kit's test, not a machine
  cmd->out.add(*app, "passthrough.png", "plain C++ scaling", "no save file");
  app->add_option("--lanes", cmd->opt.lanes, "Voxels per word")->capture_default_str();
  app->add_option("--gain", cmd->opt.gain, "Scaler gain")->capture_default_str();
  app->add_option("--shift", cmd->opt.shift, "Scaler right shift")->capture_default_str();
  app->add_option("--width", cmd->width, "Image width")->capture_default_str();
  app->add_option("--height", cmd->height, "Image height")->capture_default_str();
  out.push_back({app, [cmd] { return cmd->run(); }});
}

VRW_REGISTER_COMMANDS(90, register_passthrough)

}  // namespace vrw::cli
