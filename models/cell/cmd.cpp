// vrw cell MESH: VF-Ray through the Cell BE model (PPE + SPEs + EIB + MIC), the image, the
// stats JSON, a VCD; --check compares with the golden VF-Ray float path bit for bit;
// --table2 / --table3 give the paper's tables from simulated time.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/model_cli.h"
#include "app/options.h"
#include "app/registry.h"
#include "models/cell/testbench/bench.h"
#include "reference/error.h"
#include "reference/vfray/mesh_io.h"
#include "reference/vfray/vfray.h"
#include "testbench/common/sc_support.h"

namespace vrw::cli {
namespace {

using namespace vrw::bench::cell;

struct CellCmd {
  std::string mesh, scalar, window, tf, opacity, color, float_mode = "ieee";
  ViewOptions view;  // orthographic: the SPE kernel casts parallel rays
  double ert = 0.99, unit_length = 0;
  int spes = 6, physical = 8, table_size = 256;
  double core_mhz = 3200;
  std::optional<int> mbox_cycles;  // unset: the machine's defaults
  std::optional<double> ppe_ops;
  bool ppe_only = false, table2 = false, table3 = false, no_dma_lists = false;
  ModelOutputOptions out;

  vfray::TetMesh load() const {
    vfray::ReadOptions ro;
    ro.scalar = scalar;
    if (unit_length < 0 || !std::isfinite(unit_length)) throw param_error("--unit-length must be positive");
    ro.mesh.unit_length = unit_length;
    if (!window.empty()) {
      const auto pts = parse_point_list(window, 2, "--window");
      if (pts.size() != 1) throw param_error("--window takes one lo:hi pair");
      ro.mesh.window_given = true;
      ro.mesh.window_lo = pts[0][0];
      ro.mesh.window_hi = pts[0][1];
    }
    return vfray::read_mesh(mesh, ro);
  }
  RenderParams params(const vfray::TetMesh& m) const {
    RenderOptions r;
    static_cast<ViewOptions&>(r) = view;
    r.tf = tf;
    r.opacity = opacity;
    r.color = color;
    r.no_shading = true;
    r.ert = ert;
    r.threads = 1;
    RenderParams p = r.build(vfray::frame_volume(m));
    p.progress = false;
    return p;
  }
  CellOptions options() const {
    CellOptions o;
    o.machine.spes = spes;
    o.machine.physical_spes = physical;
    o.machine.core_mhz = core_mhz;
    if (mbox_cycles) o.machine.sw.ppe_mbox_status_cycles = o.machine.sw.ppe_mbox_write_cycles = *mbox_cycles;
    if (ppe_ops) o.machine.ppe.ops_per_instruction = *ppe_ops;  // the machine's validate refuses a bad one
    o.ppe_only = ppe_only;
    o.machine.sw.dma_lists = !no_dma_lists;
    o.machine.spu.float_mode = cellbe::parse_float_mode(float_mode);
    o.vcd = out.vcd_stem();
    o.validate();
    return o;
  }

  int run() {
    sc::install_report_handler();
    if (table2 || table3) {
      CellOptions o = options();
      // The shared datasets (../shared/data beside the checkout, or $VRW_DATA_DIR).
      const char* env = std::getenv("VRW_DATA_DIR");
      const std::string dir = env ? env : "../shared/data";
      std::vector<std::string> meshes;
      if (mesh.empty())
        meshes = {dir + "/tetra/bluntfin_q0density.off", dir + "/tetra/post_q4energy.off"};
      else
        meshes = {mesh};
      bool ok = true;
      if (table2) {
        const vfray::TetMesh m0 = load_mesh(meshes[0]);
        const RenderParams p = table_params(m0, table_size);
        const auto rows = run_table2(meshes, p, o);
        std::printf("image %dx%d, view azimuth 30 elevation 20, ramp TF\n%s", table_size, table_size,
                    format_table2(rows).c_str());
        for (const auto& r : rows)
          for (size_t i = 0; i < r.speedup.size() && i < r.paper.size(); ++i)
            ok &= std::fabs(r.speedup[i] / r.paper[i] - 1) <= 0.15;
      }
      if (table3) {
        std::vector<Table3Row> rows;
        for (const auto& mp : meshes) {
          const vfray::TetMesh m0 = load_mesh(mp);
          rows.push_back(run_table3(mp, table_params(m0, 256), o, {256, 512, 768, 1024}));
        }
        std::printf("%s", format_table3(rows).c_str());
        for (const auto& r : rows) ok &= r.r2 >= 0.99;
      }
      return ok ? kExitOk : kExitMismatch;
    }
    if (mesh.empty()) throw param_error("vrw cell: a mesh file is required (or --table2 / --table3)");
    const vfray::TetMesh m = load();
    const RenderParams p = params(m);
    CellOptions o = options();
    out.check_writable_outputs({"image"});
    const CellResult r = run_cell(m, p, o);
    bench::ModelRun run = to_model_run(r, o, m, p);
    if (out.check) run.golden = check_against_golden(m, p, r.image, golden_float_mode(o));
    return finish(run, out);
  }
};

void register_cell(CLI::App& root, std::vector<Command>& cmds) {
  auto c = std::make_shared<CellCmd>();
  auto* app = root.add_subcommand(
      "cell", "VF-Ray on the Cell BE model (PS3: PPE + 6 SPEs, EIB, MIC), checked against the golden VF-Ray caster");
  app->add_option("mesh", c->mesh,
                  "A .off or legacy .vtk tetrahedral mesh (--table2/--table3: default Blunt Fin and Oxygen Post)");
  app->add_option("--scalar", c->scalar, "VTK point array to render (default: the first point scalar)");
  app->add_option("--window", c->window, "Native scalar window lo:hi mapped to the TF domain [0,1] (default: min:max)");
  app->add_option("--unit-length", c->unit_length, "World length the TF opacity is per (default: mean cell edge)");
  app->add_option("--tf", c->tf, "Transfer function: a preset (ramp, ml, ct, iso) or a JSON file");
  app->add_option("--opacity", c->opacity, "Opacity points value:alpha,... in native units (overrides --tf)");
  app->add_option("--color", c->color, "Colour points value:r:g:b,... in native units (overrides --tf)");
  c->view.add(*app, /*with_perspective=*/false);
  app->add_option("--ert", c->ert, "Early ray termination opacity")->capture_default_str();
  app->add_option("--spes", c->spes, "SPEs running the walk (PS3: 6; a full Cell: 8 with --physical-spes 8)")
      ->capture_default_str();
  app->add_option("--physical-spes", c->physical, "SPEs on the die (8)")->capture_default_str();
  app->add_option("--core-mhz", c->core_mhz, "Core clock in MHz")->capture_default_str();
  app->add_option("--mailbox-cycles", c->mbox_cycles, "PPE cycles per libspe2 mailbox system call (default 1500)");
  app->add_option("--ppe-ops-per-instruction", c->ppe_ops,
                  "PPE instructions per kernel operation (the baseline C++ code; calibrated 11)");
  app->add_option("--float-mode", c->float_mode,
                  "SPU single precision: ieee (round to nearest, checked against the golden's default float path) or "
                  "spe (truncating, fused multiply-add: checked against the golden's SPE-order float mode)")
      ->capture_default_str();
  app->add_flag(
      "--no-dma-lists", c->no_dma_lists,
      "The SPEs fetch the entry cell, its vertices and the lighting table with one mfc_get each, not DMA lists");
  app->add_flag("--ppe-only", c->ppe_only, "The PPE-only baseline (Table II divides by it)");
  app->add_flag("--table2", c->table2,
                "Table II: speed-ups for 1..6 SPEs over the PPE-only baseline, Blunt Fin and Oxygen Post");
  app->add_flag("--table3", c->table3, "Table III: seconds against image size for 6 SPEs, 256^2..1K^2, linear fit");
  app->add_option("--table-size", c->table_size, "Image size of the Table II points")->capture_default_str();
  c->out.add(*app, "cell.png", "golden VF-Ray float path", "waveforms/cell.gtkw");
  cmds.push_back({app, [c] { return c->run(); }});
}

}  // namespace

VRW_REGISTER_COMMANDS(60, register_cell)

}  // namespace vrw::cli
