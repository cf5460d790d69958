// `hjtab query FILE --points CSV [--situation K]`: values at states, through the onboard runtime.
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/formats/text_checks.hpp"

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
  bool seen_row = false;  // a header or a row of numbers came before
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const std::string where = points + ":" + std::to_string(line_no);
    const auto fields = split_row(line);
    if (!seen_row && looks_like_header(fields)) {  // only the first line may be a header
      seen_row = true;
      continue;
    }
    seen_row = true;
    parse_row(fields, x, where);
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
  if (count == 0)
    throw Error(ErrorCode::kInvalidArgument,
                points + ": no point read (expected rows of comma-separated numbers, one column "
                         "per axis)");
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
