// `hjtab query FILE --points CSV [--situation K]`: values at states, through the onboard runtime.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"

namespace hjtab::cli {
namespace {

// Parses one CSV row of numbers; returns false for a header row (first field not a number).
bool parse_row(const std::string& line, std::vector<double>& out, const std::string& where) {
  out.clear();
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) {
    const auto b = field.find_first_not_of(" \t\r");
    const auto e = field.find_last_not_of(" \t\r");
    field = b == std::string::npos ? "" : field.substr(b, e - b + 1);
    char* end = nullptr;
    const double v = std::strtod(field.c_str(), &end);
    if (field.empty() || *end != '\0') {
      if (out.empty()) return false;
      throw Error(ErrorCode::kInvalidArgument, where + ": field '" + field + "' is not a number");
    }
    out.push_back(v);
  }
  return true;
}

void run_query(const std::string& path, const std::string& points, std::uint32_t situation) {
  const auto t = formats::open_hjt(path);
  if (situation >= hjt_situation_count(t.get()))
    throw Error(ErrorCode::kInvalidArgument, "--situation " + std::to_string(situation) + ": the file has " +
                                                 std::to_string(hjt_situation_count(t.get())) + " situations");
  std::ifstream file;
  if (points != "-") {
    file.open(points);
    if (!file) throw Error(ErrorCode::kIo, points + ": cannot open the points file");
  }
  std::istream& in = points == "-" ? std::cin : file;
  const std::uint32_t ndim = hjt_ndim(t.get());
  std::string line;
  std::vector<double> x;
  std::size_t line_no = 0, outside = 0, count = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const std::string where = points + ":" + std::to_string(line_no);
    if (!parse_row(line, x, where)) {
      if (count == 0) continue;  // a header line before the first row
      throw Error(ErrorCode::kInvalidArgument, where + ": expected numbers");
    }
    if (x.size() != ndim)
      throw Error(ErrorCode::kInvalidArgument, where + ": " + std::to_string(x.size()) + " columns, the grid has " +
                                                   std::to_string(ndim) + " axes");
    double v = 0.0;
    const hjt_status s = hjt_value(t.get(), situation, x.data(), &v);
    if (s < 0) throw Error(ErrorCode::kInvalidArgument, where + ": " + hjt_status_message(s));
    if (s == HJT_OUTSIDE) ++outside;
    std::printf("%.17g\n", v);
    ++count;
  }
  if (outside > 0)
    std::fprintf(stderr, "hjtab: note: %zu of %zu points lie outside the grid: clamped to it, %g per unit distance added\n",
                 outside, count, hjt_outside_slope(t.get()));
}

}  // namespace

namespace {
void register_query(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("query", "Print the interpolated value at each state of a CSV file, one per line");
  struct Args {
    std::string path, points;
    std::uint32_t situation = 0;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("FILE", a->path, "a .hjt file")->required();
  cmd->add_option("--points", a->points, "CSV file of states, one per row, one column per axis ('-' for stdin)")->required();
  cmd->add_option("--situation", a->situation, "situation index (see hjtab info)");
  cmd->callback([&action, a] { action = [a] { run_query(a->path, a->points, a->situation); }; });
}

const CommandRegistrar registrar{"query", register_query};
}  // namespace

}  // namespace hjtab::cli
