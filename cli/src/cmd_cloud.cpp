// `hjtab cloud IN.hjt -o OUT.hjt --model NAME --horizon D --levels a,b`: adds an attainable-set
// CLOUD section (hjb::make_cloud_section) to a table, keeping every other section as it is.
#include <cstdio>
#include <cstring>
#include <memory>

#include "commands.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/cloud.hpp"
#include "hjtab/hjt_layout.h"

namespace hjtab::cli {
namespace {

struct CloudArgs {
  std::string in, out, model;
  hjb::CloudOptions options;
  std::vector<double> reference;
};

void add_cloud(const CloudArgs& a) {
  formats::check_output_path(a.out);  // before generating the cloud
  hjb::CloudOptions o = a.options;
  o.reference = a.reference;
  const std::vector<unsigned char> cloud = hjb::make_cloud_section(a.model, o);
  std::vector<formats::HjtSection> sections;
  {
    formats::HjtHandle t = formats::open_hjt(a.in);
    for (std::uint32_t i = 0; i < hjt_section_count(t.get()); ++i) {
      hjt_section_view v;
      hjt_section(t.get(), i, &v);
      formats::HjtSection s;
      s.type = v.type;
      s.codec = v.codec;
      s.situation = v.situation;
      const auto* p = static_cast<const unsigned char*>(v.data);
      s.payload.assign(p, p + v.length);
      s.decoded_length = v.decoded_length;
      sections.push_back(std::move(s));
    }
  }
  formats::HjtSection s;
  s.type = HJT_SECTION_CLOUD;
  s.codec = HJT_CODEC_NONE;
  s.payload = cloud;
  sections.push_back(std::move(s));
  formats::write_checked_container(a.out, sections);
  hjt_cloud_header h;
  std::memcpy(&h, cloud.data(), sizeof h);
  std::printf("wrote %s: cloud of %u points (%u controls, %u segments) x %u clouds, horizon %g s\n",
              a.out.c_str(), h.point_count, h.alphabet_size, h.segment_count, h.cloud_count, h.horizon);
}

void register_cloud(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("cloud", "Add an attainable-set cloud (CLOUD section) to a .hjt table");
  auto a = std::make_shared<CloudArgs>();
  cmd->add_option("input", a->in, "input .hjt file")->required();
  cmd->add_option("-o,--output", a->out, "output .hjt file (may equal the input)")->required();
  cmd->add_option("--model", a->model, "model name (unicycle, auv3dof, integrator2d, ...)")->required();
  cmd->add_option("--horizon", a->options.horizon, "control horizon Delta [s]")->required();
  cmd->add_option("--levels", a->options.levels, "alphabet levels per control axis")->delimiter(',')->required();
  cmd->add_option("--switches", a->options.switches, "control switches within Delta (piecewise-constant)");
  cmd->add_option("--ras-steps", a->options.ras_steps, "RAS-MPC intermediate steps N_T to store");
  cmd->add_option("--max-step", a->options.max_step, "RK4 step bound [s] (default 0.5 / K_f)");
  cmd->add_option("--time-weight", a->options.time_weight, "running cost per second");
  cmd->add_option("--control-weights", a->options.control_weights, "running cost R_k u_k^2")->delimiter(',');
  cmd->add_option("--reference", a->reference, "reference state (default zeros)")->delimiter(',');
  cmd->callback([&action, a] { action = [a] { add_cloud(*a); }; });
}

const CommandRegistrar registrar{"cloud", register_cloud};
}  // namespace

}  // namespace hjtab::cli
