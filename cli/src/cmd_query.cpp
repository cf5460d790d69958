// `hjtab query FILE --points CSV [--situation K | --all-situations] [--gradient] [--control]`:
// values at states through the onboard runtime (archival codecs decoded here), gradients, controls.
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/formats/text_checks.hpp"
#include "query_table.hpp"

namespace hjtab::cli {
namespace {

// The fields of one CSV line, blanks trimmed.
std::vector<std::string> split_row(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) {
    const auto b = field.find_first_not_of(" \t\r");
    const auto e = field.find_last_not_of(" \t\r");
    fields.push_back(b == std::string::npos ? "" : field.substr(b, e - b + 1));
  }
  return fields;
}

// A header names columns: every field starts with a letter, '_' or a quote and is not a number
// such as `nan` or `inf` (so `1;2` is not one, nor `inf,2`).
bool looks_like_header(const std::vector<std::string>& fields) {
  for (const auto& f : fields) {
    const auto c = f.empty() ? '\0' : f[0];
    if (!(std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == '"' || c == '\''))
      return false;
    char* end = nullptr;
    std::strtod(f.c_str(), &end);
    if (*end == '\0') return false;
  }
  return !fields.empty();
}

// Parses one CSV row of numbers; throws naming the field that is not a number.
void parse_row(const std::vector<std::string>& fields, std::vector<double>& out,
               const std::string& where) {
  out.clear();
  for (const auto& field : fields) {
    char* end = nullptr;
    const double v = std::strtod(field.c_str(), &end);
    if (field.empty() || *end != '\0')
      throw Error(ErrorCode::kInvalidArgument,
                  where + ": field '" + formats::printable(field.substr(0, 60)) +
                      "' is not a number (expected numbers separated by commas)");
    out.push_back(v);
  }
}

struct QueryArgs {
  std::string path, points, situation;
  bool all = false, gradient = false, control = false;
};

// The header of --gradient / --control output: value, dV/d<axis>..., u_<control>..., d_<dist>...
std::string feature_header(const HjtFile& f, const hjb::Policy* policy, bool gradient) {
  std::string h = "value";
  if (gradient)
    for (const Axis& a : f.grid.axes()) h += ",dV/d" + a.name;
  if (policy) {
    for (const auto& n : policy->control_names) h += ",u_" + n;
    for (const auto& n : policy->disturbance_names) h += ",d_" + n;
  }
  return h;
}

void run_query(const QueryArgs& a) {
  const HjtFile f(a.path);
  const std::vector<std::uint32_t> picked = pick_situations(f, a.situation, a.all);
  if (a.all && (a.gradient || a.control))
    throw Error(ErrorCode::kInvalidArgument,
                "--gradient and --control answer one situation: pick it with --situation");
  std::vector<SituationValue> values;
  for (std::uint32_t k : picked) values.emplace_back(f, k);
  std::optional<hjb::Policy> policy;
  if (a.control) policy = situation_policy(f, picked[0]);
  std::ifstream file;
  if (a.points != "-") {
    file.open(a.points);
    if (!file) throw Error(ErrorCode::kIo, a.points + ": cannot open the points file");
  }
  std::istream& in = a.points == "-" ? std::cin : file;
  const std::size_t ndim = f.grid.ndim();
  std::string line, out;
  std::vector<double> x;
  std::size_t line_no = 0, outside = 0, count = 0;
  bool seen_row = false;  // a header or a row of numbers came before
  if (a.all) {
    for (std::size_t i = 0; i < picked.size(); ++i) out += (i ? "," : "") + f.label(picked[i]);
    std::printf("%s\n", out.c_str());
  } else if (a.gradient || a.control) {
    std::printf("%s\n", feature_header(f, policy ? &*policy : nullptr, a.gradient).c_str());
  }
  char buf[32];
  const auto put = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    out += out.empty() ? "" : ",";
    out += buf;
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const std::string where = a.points + ":" + std::to_string(line_no);
    const auto fields = split_row(line);
    if (!seen_row && looks_like_header(fields)) {  // only the first line may be a header
      seen_row = true;
      continue;
    }
    seen_row = true;
    parse_row(fields, x, where);
    if (x.size() != ndim)
      throw Error(ErrorCode::kInvalidArgument, where + ": " + std::to_string(x.size()) +
                                                   " columns, the grid has " +
                                                   std::to_string(ndim) + " axes");
    out.clear();
    bool out_here = false;
    for (std::size_t i = 0; i < values.size(); ++i) {
      double v = 0.0;
      const hjt_status s = values[i](x, &v);
      if (s < 0)
        throw Error(
            ErrorCode::kInvalidArgument,
            where + ": situation " + std::to_string(picked[i]) + ": " + hjt_status_message(s));
      out_here = out_here || s == HJT_OUTSIDE;
      put(v);
    }
    if (a.gradient || a.control) {
      const std::vector<double> g = hjb::value_gradient(
          f.grid, [&](std::span<const double> y) { return values[0].value(y); }, x);
      if (a.gradient)
        for (double d : g) put(d);
      if (policy) {
        for (double u : policy->control(x, g)) put(u);
        if (policy->disturbance)
          for (double d : policy->disturbance(x, g)) put(d);
      }
    }
    if (out_here) ++outside;
    std::printf("%s\n", out.c_str());
    ++count;
  }
  if (count == 0)
    throw Error(ErrorCode::kInvalidArgument,
                a.points +
                    ": no point read (expected rows of comma-separated numbers, one column "
                    "per axis)");
  if (outside > 0)
    std::fprintf(stderr,
                 "hjtab: note: %zu of %zu points lie outside the grid: clamped to it, %g per unit "
                 "distance added\n",
                 outside, count, hjt_outside_slope(f.handle.get()));
  for (std::size_t i = 0; i < values.size(); ++i)
    if (values[i].decoded_here()) {
      std::fprintf(stderr,
                   "hjtab: note: situation %u is stored with an archival codec: decoded by the "
                   "tools (hjtab::compress::decode), not the onboard runtime\n",
                   picked[i]);
      break;
    }
}

}  // namespace

namespace {
void register_query(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "query", "Print the interpolated value at each state of a CSV file, one per line");
  auto a = std::make_shared<QueryArgs>();
  cmd->add_option("FILE", a->path, "a .hjt file")->required();
  cmd->add_option("--points", a->points,
                  "CSV file of states, one per row, one column per axis ('-' for stdin)")
      ->required();
  cmd->add_option("--situation", a->situation,
                  "situation index (0-based, see hjtab info) or parameter values name=v,...; "
                  "required when the file holds several");
  cmd->add_flag("--all-situations", a->all, "one column per situation, with a header line");
  cmd->add_flag("--gradient", a->gradient,
                "also print the central-difference gradient dV/dx_k (header line first)");
  cmd->add_flag("--control", a->control,
                "also print the optimal control (and a game's disturbance) of the table's model");
  cmd->callback([&action, a] { action = [a] { run_query(*a); }; });
}

const CommandRegistrar registrar{"query", register_query};
}  // namespace

}  // namespace hjtab::cli
