// `hjtab cloud IN.hjt -o OUT.hjt --horizon D --levels a,b`: adds an attainable-set CLOUD section
// for the table's own model and situations to a table, keeping every other section as it is;
// SE(2) clouds are a family over the table's non-pose axes (the AUV's u, v, r).
#include <cstdio>
#include <cstring>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/formats/text_checks.hpp"
#include "hjtab/hjb/cloud.hpp"
#include "hjtab/hjb/situation_cloud.hpp"
#include "hjtab/hjt_layout.h"

namespace hjtab::cli {
namespace {

struct CloudArgs {
  std::string in, out, model;
  hjb::CloudOptions options;
  std::vector<double> reference;
  std::vector<std::size_t> family_nodes;  // empty: the table's nodes on each non-pose axis
  int situation = -1;  // -1: every situation (they may differ only by their current)
};

// The cloud from the table's own model: every situation's stored parameters (its current becomes
// that situation's drift); a table without a stored spec needs --model and gets its defaults.
std::vector<unsigned char> table_cloud(const CloudArgs& a, const hjt_table* t, const hjb::CloudOptions& o) {
  const std::uint32_t count = hjt_situation_count(t), p = hjt_param_count(t);
  std::vector<std::vector<double>> params(count, std::vector<double>(p));
  for (std::uint32_t s = 0; s < count; ++s)
    if (p > 0) hjt_situation_params(t, s, params[s].data());
  const std::string text = formats::metadata_text(t, a.in);  // plain or zstd (compressed files)
  formats::check_json_depth(text, a.in + ": METADATA");
  const auto head = nlohmann::json::parse(text, nullptr, false);
  const std::string metadata =
      head.is_object() && head.contains("metadata") ? head["metadata"].dump() : "{}";
  if (a.situation >= 0) {  // the cloud of one situation, its current the drift for all
    if (static_cast<std::size_t>(a.situation) >= params.size())
      throw Error(ErrorCode::kInvalidArgument, "--situation " + std::to_string(a.situation) + ": " +
                                                   a.in + " has situations 0 to " +
                                                   std::to_string(params.size() - 1));
    params = {params[static_cast<std::size_t>(a.situation)]};
  }
  hjb::TableCloudGrid grid;  // SE(2) clouds get a family over the table's non-pose axes
  for (std::uint32_t k = 0; k < hjt_ndim(t); ++k) {
    hjt_axis_info ai;
    if (hjt_axis(t, k, &ai) != HJT_OK) break;
    grid.axes.push_back({ai.name ? ai.name : "", ai.lo, ai.hi, ai.n, ai.periodic != 0, ai.unit ? ai.unit : ""});
  }
  grid.family_nodes = a.family_nodes;
  bool defaults = false;
  try {
    std::string summary;
    std::vector<unsigned char> cloud =
        hjb::make_table_cloud(metadata, params, grid, a.model, o, a.in, &defaults, &summary);
    if (defaults)
      std::fprintf(stderr, "cloud: %s holds no model spec; used %s's default parameters\n",
                   a.in.c_str(), a.model.c_str());
    if (!summary.empty()) std::printf("cloud: %s\n", summary.c_str());
    return cloud;
  } catch (const Error& e) {
    // Only the situations' disagreement is solved by one situation's cloud.
    const std::string what = e.what();
    if (e.code() != ErrorCode::kUnsupported || (what.find("from situation 0") == std::string::npos &&
                                                what.find("than situation 0") == std::string::npos))
      throw;
    throw Error(e.code(), std::string(e.what()) + "; --situation K builds the cloud of situation K alone");
  }
}

void add_cloud(const CloudArgs& a) {
  formats::check_output_path(a.out);  // before generating the cloud
  hjb::CloudOptions o = a.options;
  o.reference = a.reference;
  std::vector<unsigned char> cloud;
  std::vector<formats::HjtSection> sections;
  {
    formats::HjtHandle t = formats::open_hjt(a.in);
    cloud = table_cloud(a, t.get(), o);
    sections = formats::copy_sections(t.get());
  }
  formats::HjtSection s;
  s.type = HJT_SECTION_CLOUD;
  s.codec = HJT_CODEC_NONE;
  s.payload = cloud;
  sections.push_back(std::move(s));
  formats::write_checked_container(a.out, sections);
  hjt_cloud_header h;
  std::memcpy(&h, cloud.data(), sizeof h);
  std::printf("wrote %s: cloud of %u points (%u controls, %u segments) x %u clouds, horizon %g s%s\n",
              a.out.c_str(), h.point_count, h.alphabet_size, h.segment_count, h.cloud_count, h.horizon,
              h.drift_count == 0   ? ""
              : h.drift_count == 1 ? ", one drift (current) for all situations"
                                   : ", a drift (current) per situation");
}

void register_cloud(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("cloud", "Add an attainable-set cloud (CLOUD section) to a .hjt table");
  auto a = std::make_shared<CloudArgs>();
  cmd->add_option("input", a->in, "input .hjt file")->required();
  cmd->add_option("-o,--output", a->out, "output .hjt file (may equal the input)")->required();
  cmd->add_option("--model", a->model,
                  "model name, checked against the table's own; needed only for a table without a "
                  "stored spec (then the model's default parameters)");
  cmd->add_option("--horizon", a->options.horizon, "control horizon Delta [s]")->required();
  cmd->add_option("--levels", a->options.levels, "alphabet levels per control axis")->delimiter(',')->required();
  cmd->add_option("--switches", a->options.switches, "control switches within Delta (piecewise-constant)");
  cmd->add_option("--ras-steps", a->options.ras_steps, "RAS-MPC intermediate steps N_T to store");
  cmd->add_option("--max-step", a->options.max_step, "RK4 step bound [s] (default 0.5 / K_f)");
  cmd->add_option("--time-weight", a->options.time_weight, "running cost per second");
  cmd->add_option("--control-weights", a->options.control_weights, "running cost R_k u_k^2")->delimiter(',');
  cmd->add_option("--situation", a->situation,
                  "build the cloud of this situation's model only (0-based; default: one cloud for "
                  "all situations, which may differ only by a uniform current)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--reference", a->reference, "reference state (default zeros)")->delimiter(',');
  cmd->add_option("--family-nodes", a->family_nodes,
                  "SE(2) clouds: members per non-pose axis (e.g. u, v, r), over the table's range "
                  "(default: the table's own nodes)")
      ->delimiter(',');
  cmd->callback([&action, a] { action = [a] { add_cloud(*a); }; });
}

const CommandRegistrar registrar{"cloud", register_cloud};
}  // namespace

}  // namespace hjtab::cli
