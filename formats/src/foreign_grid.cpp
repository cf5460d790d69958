// The grid of a foreign array: --grid/--periodic, a strict sidecar FILE.json, or the file's own
// fields; never silently index axes, and one periodic convention per field with the other refused.
#include "hjtab/formats/foreign_grid.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "hjtab/error.hpp"
#include "set_description.hpp"

namespace hjtab::formats {

namespace {
Error option_error(const std::string& what) { return Error(ErrorCode::kInvalidArgument, what); }

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t k = 0; k <= s.size(); ++k)
    if (k == s.size() || s[k] == sep) {
      out.push_back(s.substr(start, k - start));
      start = k + 1;
    }
  return out;
}

double number(const std::string& text, const std::string& field) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v))
    throw option_error("--grid: " + field + " = '" + text + "' is not a finite number");
  return v;
}
}  // namespace

ForeignGrid parse_foreign_grid(const std::string& grid, const std::string& periodic) {
  ForeignGrid g;
  if (!grid.empty())
    for (const std::string& item : split(grid, ',')) {
      const auto f = split(item, ':');
      if (f.size() != 4 || f[0].empty())
        throw option_error("--grid: '" + item + "' is not NAME:LO:HI:N (e.g. 'x:-1:1:41')");
      Axis a{f[0], number(f[1], f[0] + " lo"), number(f[2], f[0] + " hi"), 0, false, ""};
      const double n = number(f[3], f[0] + " n");
      if (!(n >= 2 && n <= double(1u << 30)) || n != std::floor(n))
        throw option_error("--grid: " + f[0] + " n = " + f[3] + ", expected a whole number >= 2");
      a.n = static_cast<std::size_t>(n);
      for (const Axis& b : g.axes)
        if (b.name == a.name) throw option_error("--grid: axis '" + a.name + "' is named twice");
      try {
        a.validate();
      } catch (const Error& e) {
        throw option_error(std::string("--grid: ") + e.what());
      }
      g.axes.push_back(a);
    }
  if (g.axes.size() > kMaxDims)
    throw option_error("--grid: " + std::to_string(g.axes.size()) + " axes, at most 8");
  if (!periodic.empty())
    for (const std::string& name : split(periodic, ',')) {
      if (name.empty()) throw option_error("--periodic: an empty axis name in '" + periodic + "'");
      g.periodic.push_back(name);
    }
  return g;
}

}  // namespace hjtab::formats

namespace hjtab::formats::detail {

namespace {
Error format_error(const std::string& file, const std::string& what) {
  return Error(ErrorCode::kFormat, file + ": " + what);
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// Periods a user's angle axis has; a bound that gives one only under the other convention
// betrays a file written that way.
bool known_period(double p) {
  for (double q : {2 * std::numbers::pi, std::numbers::pi, 360.0, 180.0})
    if (std::abs(p - q) <= 1e-6 * q) return true;
  return false;
}

std::string reading(double lo, double hi, std::size_t n) {
  return "[" + num(lo) + ", " + num(hi) + ") spacing " + num((hi - lo) / static_cast<double>(n));
}

// A native periodic axis (max = last node) whose max is rather the period end is refused.
Axis from_native(const NativeAxis& a, const std::string& file, const std::string& field) {
  Axis axis{a.name, a.min, a.max, a.n, a.periodic, ""};
  if (a.periodic && a.n >= 2) {
    const double n = static_cast<double>(a.n);
    axis.hi = a.min + (a.max - a.min) / (n - 1) * n;  // helperOC: max is the last node
    if (known_period(a.max - a.min) && !known_period(axis.hi - a.min))
      throw format_error(
          file, field + " axis '" + a.name + "' (periodic, n = " + std::to_string(a.n) +
                    "): max = " + num(a.max) + " read as the last node (hjtab's and helperOC's " +
                    "convention) gives " + reading(a.min, axis.hi, a.n) +
                    ", read as the period end " + reading(a.min, a.max, a.n) +
                    "; the file looks written the second way: store max = " +
                    num(a.min + (a.max - a.min) * (n - 1) / n) +
                    " (the last node), or state the grid with --grid or a sidecar");
  }
  try {
    axis.validate();
  } catch (const Error& e) {
    throw format_error(file, field + ": " + e.what());
  }
  return axis;
}

// A sidecar / --grid periodic axis (hi = period end) whose hi is rather the last node is refused.
void check_period_end(const Axis& a, const std::string& file, const std::string& source) {
  if (!a.periodic) return;
  const double n = static_cast<double>(a.n), last_read = a.lo + (a.hi - a.lo) / (n - 1) * n;
  if (known_period(last_read - a.lo) && !known_period(a.hi - a.lo))
    throw format_error(
        file, source + " axis '" + a.name + "' (periodic, n = " + std::to_string(a.n) + "): hi = " +
                  num(a.hi) + " read as the period end (the convention of sidecars and --grid) " +
                  "gives " + reading(a.lo, a.hi, a.n) + ", read as the last node " +
                  reading(a.lo, last_read, a.n) + "; state hi = " + num(last_read) +
                  " (the period end)");
}

std::string shape_text(const std::vector<std::size_t>& shape) {
  std::string s;
  for (auto n : shape) s += (s.empty() ? "" : " x ") + std::to_string(n);
  return s;
}

// The refusal of an array without a grid shows the sidecar and the --grid to write.
[[noreturn]] void refuse_no_grid(const std::string& file, const std::vector<std::size_t>& shape) {
  nlohmann::ordered_json axes = nlohmann::ordered_json::array();  // keys in the order to write
  std::string grid;
  for (std::size_t k = 0; k < shape.size(); ++k) {
    axes.push_back({{"name", axis_name(k)}, {"lo", 0}, {"hi", 1}, {"n", shape[k]}});
    if (!grid.empty()) grid += ',';  // appends: GCC 12's -Wrestrict misfires on "lit" + string
    grid.append(axis_name(k)).append(":0:1:").append(std::to_string(shape[k]));
  }
  throw format_error(file, "the array (" + shape_text(shape) + ") has no grid; write the sidecar " +
                               file + ".json as " + nlohmann::ordered_json{{"axes", axes}}.dump() +
                               " (your lo/hi and names; \"periodic\": true with hi = the period "
                               "end for an angle), or pass --grid '" +
                               grid + "' [--periodic NAME]");
}

void check_shape(const std::vector<Axis>& axes, const std::vector<std::size_t>& shape,
                 bool trailing, const std::string& file, const std::string& source) {
  std::vector<std::size_t> n;
  for (const Axis& a : axes) n.push_back(a.n);
  const bool same = n == shape;
  const bool with_situations =
      trailing && shape.size() == n.size() + 1 && std::equal(n.begin(), n.end(), shape.begin());
  if (!same && !with_situations)
    throw format_error(file, source + " states a grid of " + shape_text(n) +
                                 " nodes, the array is " + shape_text(shape));
}
}  // namespace

void refuse_grid_option(const formats::ForeignGrid& option, const std::string& file) {
  if (!option.empty())
    throw Error(ErrorCode::kInvalidArgument,
                file +
                    ": carries hjtab's own grid description; --grid and --periodic apply to "
                    "foreign arrays only");
}

ForeignAxes foreign_axes(const std::filesystem::path& path, const std::vector<std::size_t>& shape,
                         const std::optional<std::vector<NativeAxis>>& native,
                         const std::string& native_field, const formats::ForeignGrid& option,
                         bool trailing_situations) {
  const std::string file = path.string();
  std::filesystem::path side = path;
  side += ".json";
  const bool has_side = std::filesystem::exists(side);
  ForeignAxes g;
  // The native axes stay in use unless --grid or the sidecar replaces them.
  bool use_native = native.has_value() && option.axes.empty();
  std::vector<NativeAxis> nat = use_native ? *native : std::vector<NativeAxis>{};
  if (!option.axes.empty()) {
    g.axes = option.axes;
    g.source = "--grid";
  } else if (has_side) {
    if (use_native)
      throw format_error(file, "has its own grid (" + native_field + ") and a sidecar " +
                                   side.string() + "; remove one, or state the grid with --grid");
    const auto text = read_file(side);
    g.sidecar = parse_json_object(std::string(text.begin(), text.end()), side.string(), "sidecar");
    g.axes = axes_from_description(g.sidecar, side.string());
    g.source = side.string();
  } else if (!use_native) {
    refuse_no_grid(file, shape);
  } else {
    g.source = native_field;
  }
  for (const std::string& name : option.periodic) {
    bool found = false;
    std::string names;
    auto mark = [&](const std::string& n, bool& periodic) {
      names += (names.empty() ? "" : ", ") + n;
      if (n == name) found = periodic = true;
    };
    if (use_native)
      for (auto& a : nat) mark(a.name, a.periodic);
    else
      for (auto& a : g.axes) mark(a.name, a.periodic);
    if (!found)
      throw Error(ErrorCode::kInvalidArgument,
                  file + ": --periodic " + name + ": no such axis; the axes are " + names);
  }
  if (use_native) {
    for (const NativeAxis& a : nat) g.axes.push_back(from_native(a, file, native_field));
  } else {
    for (Axis& a : g.axes) {
      check_period_end(a, file, g.source);
      try {
        a.validate();  // hi may now be the end of a period
      } catch (const Error& e) {
        throw format_error(file, g.source + ": " + e.what());
      }
    }
  }
  check_shape(g.axes, shape, trailing_situations, file, g.source);
  return g;
}

TableSet foreign_set(const ForeignAxes& g, std::vector<std::vector<double>> values,
                     const std::string& file) {
  if (!g.sidecar.is_null()) {
    auto d = g.sidecar;
    d["axes"] = detail::describe_axes(g.axes);  // with --periodic applied
    if (!d.contains("parameters")) {
      d["parameters"] = nlohmann::json::array();
      for (std::size_t k = 0; k < values.size(); ++k)
        d["parameters"].push_back(values.size() == 1 ? nlohmann::json::array()
                                                     : nlohmann::json::array({k}));
      if (values.size() > 1 && !d.contains("parameter_names"))
        d["parameter_names"] = nlohmann::json::array({"situation"});
    }
    return set_from_description(d, std::move(values), g.source);
  }
  const Grid grid(g.axes);
  if (values.size() == 1) return single_table_set(grid, std::move(values[0]), file);
  TableSet set(grid, {"situation"});
  for (std::size_t k = 0; k < values.size(); ++k)
    set.add({static_cast<double>(k)}, Table(grid, std::move(values[k])));
  return set;
}

}  // namespace hjtab::formats::detail
