// report.md and report.html side by side from one list of blocks; figures from report_plots.hpp.
#include "report_render.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "report_plots.hpp"

namespace hjtab::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

void write_file(const fs::path& path, const std::string& text) {
  formats::AtomicFile f(path);
  f.write({reinterpret_cast<const unsigned char*>(text.data()), text.size()});
  f.commit();
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string html_escape(const std::string& t) {
  std::string o;
  for (char c : t)
    o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return o;
}

std::string num(double v) {
  char b[32];
  if (v == std::floor(v) && std::abs(v) < 1e15)
    std::snprintf(b, sizeof b, "%.0f", v);  // counts, sizes
  else
    std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::string md_cell(const std::string& t) {
  std::string o;
  for (char c : t) o += c == '|' ? std::string("\\|") : std::string(1, c);
  return o;
}
std::string num(const json& v) {
  return v.is_number() ? num(v.get<double>()) : v.is_string() ? v.get<std::string>() : v.dump();
}

// A budget cell of the decision row: "rate (max |dJ|)" of the pair a/b, "-" without it.
std::string decision_cell(const json& q, const char* a, const char* b) {
  if (!q.contains("decision")) return "-";
  for (const auto& p : q["decision"]["pairs"])
    if (p["a"] == a && p["b"] == b) return num(p["rate"]) + " (" + num(p["dj_max"]) + ")";
  return "-";
}

// Markdown and HTML built together.
class Doc {
 public:
  explicit Doc(fs::path dir) : dir_(std::move(dir)) {}
  void heading(int level, const std::string& t) {
    md_ << std::string(level, '#') << ' ' << t << "\n\n";
    html_ << "<h" << level << ">" << html_escape(t) << "</h" << level << ">\n";
  }
  void para(const std::string& t) {
    md_ << t << "\n\n";
    html_ << "<p>" << html_escape(t) << "</p>\n";
  }
  void table(const std::vector<std::string>& head,
             const std::vector<std::vector<std::string>>& rows) {
    html_ << "<table><tr>";
    for (const auto& h : head)
      md_ << "| " << md_cell(h) << ' ', html_ << "<th>" << html_escape(h) << "</th>";
    md_ << "|\n";
    for (std::size_t i = 0; i < head.size(); ++i) md_ << "|---";
    md_ << "|\n";
    html_ << "</tr>\n";
    for (const auto& r : rows) {
      html_ << "<tr>";
      for (const auto& c : r)
        md_ << "| " << md_cell(c) << ' ', html_ << "<td>" << html_escape(c) << "</td>";
      md_ << "|\n";
      html_ << "</tr>\n";
    }
    md_ << "\n";
    html_ << "</table>\n";
  }
  void figure(const std::string& file, const std::string& caption) {
    if (!fs::exists(dir_ / file)) return para("(figure " + file + " not drawn: no data)");
    md_ << "![" << caption << "](" << file << ")\n\n";
    html_ << "<figure><img alt=\"" << html_escape(caption) << "\" src=\"data:image/png;base64,"
          << base64(read_file(dir_ / file)) << "\"><figcaption>" << html_escape(caption)
          << "</figcaption></figure>\n";
  }
  std::string md() const { return md_.str(); }
  std::string html(const std::string& title) const {
    return "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + html_escape(title) +
           "</title><style>body{font-family:sans-serif;max-width:60em;margin:2em "
           "auto}table{border-collapse:collapse}"
           "td,th{border:1px solid #999;padding:2px "
           "6px;text-align:right}img{max-width:100%}</style></head><body>\n" +
           html_.str() + "</body></html>\n";
  }

 private:
  fs::path dir_;
  std::ostringstream md_, html_;
};

void run_plots(const fs::path& dir) {
  const fs::path script = dir / "plots.py";
  write_file(script, kReportPlotScript);
  const std::string cmd = "MPLBACKEND=Agg /usr/bin/python3 '" + script.string() + "' '" +
                          (dir / "report.json").string() + "' '" + dir.string() + "' 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw Error(ErrorCode::kIo, "report: cannot run /usr/bin/python3");
  std::string output;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) output += buf;
  const int status = pclose(p);
  if (status != 0)
    throw Error(ErrorCode::kIo,
                "report: the plot script " + script.string() + " failed: " + output);
}

}  // namespace

std::string base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto byte = [&](std::size_t i) {
    return i < in.size() ? static_cast<unsigned>(static_cast<unsigned char>(in[i])) : 0u;
  };
  std::string o;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const unsigned v = byte(i) << 16 | byte(i + 1) << 8 | byte(i + 2);
    o += k[v >> 18];
    o += k[(v >> 12) & 63];
    o += i + 1 < in.size() ? k[(v >> 6) & 63] : '=';
    o += i + 2 < in.size() ? k[v & 63] : '=';
  }
  return o;
}

void write_report(const std::string& out, const json& r) {
  const fs::path dir(out);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir))
    throw Error(ErrorCode::kIo, out + ": cannot create the report folder");
  write_file(dir / "report.json", r.dump(1));
  run_plots(dir);
  Doc d(dir);
  d.heading(1, "hjtab error-bound report: " + r.value("table", std::string()));
  const std::string model = r.value("model", std::string());
  d.para((model.empty() ? std::string("No model known (none in the metadata, no --model)")
                        : "Model " + model) +
         ", " + num(r["grid_nodes"]) + " grid nodes, " + num(r["situations"]) +
         " situations. Every number and figure below is in report.json.");
  if (r.contains("skipped") && !r["skipped"].empty()) {
    std::vector<std::vector<std::string>> rows;
    for (const auto& k : r["skipped"]) rows.push_back({num(k["section"]), num(k["reason"])});
    d.para("Skipped (report.json \"skipped\"):");
    d.table({"section", "why"}, rows);
  }

  d.heading(2, "1. Attainable sets (Proposition 2)");
  const json& at = r["attainable"];
  if (at.contains("note")) d.para(at["note"]);
  if (!at["rows"].empty()) {
    d.para(
        "A_eps: constant controls from Omega_eps (uniform levels per control axis) over Delta, "
        "against a dense "
        "reference (" +
        num(at["reference_levels"]) + " levels per axis, constant, plus " +
        num(at["reference_sequences"]) + " random piecewise-constant sequences with " +
        num(at["reference_switches"]) + " switches), from the state " + num(at["state"]) +
        ", model " + num(at["model"]) + " with " + num(at["parameters"]) +
        ": K_f = " + num(at["lipschitz_bound"]) + ", K = " + num(at["speed_bound"]) +
        ". Bound: Delta (eps + Delta K_f K), with K_f K (or the model's direct bound on |d/dt f|, "
        "the rate column) taken where the trajectories from the state can be within Delta "
        "(docs/report.md).");
    std::vector<std::vector<std::string>> rows;
    for (const auto& q : at["rows"])
      rows.push_back({num(q["horizon"]), num(q["alphabet_size"]), num(q["eps"]),
                      num(q["drift_rate"]), num(q["hausdorff"]), num(q["bound"]),
                      q["hausdorff"].get<double>() <= q["bound"].get<double>() ? "yes" : "NO"});
    d.table({"Delta [s]", "|Omega_eps|", "eps", "rate", "d_H measured", "Prop. 2 bound", "within"},
            rows);
  }
  d.figure("fig_value_attainable.png",
           "Value isolines with the attainable set at a state (seed Fig. 1)");
  d.figure("fig_hausdorff.png",
           "Hausdorff distance vs Delta and alphabet size, with the Proposition 2 bound");

  d.heading(2, "2. Interpolation (Proposition 3)");
  const json& in = r["interpolation"];
  if (in.contains("note")) d.para(in["note"]);
  d.para("Reference: " + num(in["reference"]) + ", at " + num(in["points"]) +
         " random points; bound max|V_i - V_j| + "
         "c delta with c the largest finite-difference gradient and delta the cell diagonal.");
  std::vector<std::vector<std::string>> irows;
  for (const auto& q : in["situations"])
    irows.push_back({num(q["situation"]), num(q["multilinear"]["max"]),
                     num(q["multilinear"]["rms"]), num(q["simplex"]["max"]),
                     num(q["simplex"]["rms"]), num(q["bound"]["min"]), num(q["c"]), num(q["delta"]),
                     num(q["bound_violations"])});
  d.table({"situation", "multilinear max", "multilinear rms", "simplex max", "simplex rms",
           "min bound", "c", "delta", "points over bound"},
          irows);
  d.figure("fig_interpolation.png", "Interpolation error histograms");

  d.heading(2, "3. Compression");
  const json& co = r["compression"];
  d.para("Codec " + num(co["codec"]) + ", tolerance " + num(co["tolerance_relative"]) +
         " x value range; errors over "
         "every node and at " +
         num(co["points"]) + " random points (interpolated decoded vs raw).");
  std::vector<std::vector<std::string>> crows;
  for (const auto& q : co["situations"])
    crows.push_back({num(q["situation"]), num(q["codec"]), num(q["tolerance"]), num(q["node_max"]),
                     num(q["random_points"]["max"]),
                     num(q["raw_bytes"].get<double>() / q["bytes"].get<double>())});
  d.table({"situation", "codec", "tolerance", "node max", "random-point max", "ratio"}, crows);
  if (co.contains("file_compression") && co["file_compression"].contains("situations")) {
    // The file's own record, written by `hjtab compress` when it encoded this file's VALUES.
    std::vector<std::vector<std::string>> frows;
    for (const auto& q : co["file_compression"]["situations"])
      frows.push_back({num(q.value("situation", json())), num(q.value("codec", json())),
                       num(q.value("tolerance", json())), num(q.value("measured_max_error", json())),
                       num(q.value("bytes", json())),
                       q.value("bytes", 0.0) > 0 ? num(q.value("raw_bytes", 0.0) / q.value("bytes", 0.0))
                                                 : "-"});
    d.para("This file's own compression (hjtab compress, measured over every node when it was "
           "written):");
    d.table({"situation", "codec", "tolerance", "measured max error", "bytes", "ratio"}, frows);
  }
  d.figure("fig_compression.png", "Compression error histogram at random points");

  d.heading(2, "4. Solver convergence");
  std::vector<std::vector<std::string>> vrows;
  for (const auto& q : r["convergence"]["situations"])
    vrows.push_back(
        {num(q["situation"]), num(q["scheme"]), num(q["termination"]), num(q["iterations"]),
         q["residuals"].empty() ? "-" : num(q["residuals"].back()), num(q["wall_seconds"])});
  d.table({"situation", "scheme", "termination", "iterations", "last residual", "seconds"}, vrows);
  std::vector<std::vector<std::string>> frows;
  for (const auto& q : r["convergence"]["refinement"])
    frows.push_back({num(q["situation"]), num(q["factor"]), num(q["coarse_nodes"]),
                     num(q["fine_nodes"]), num(q["node_max_difference"]),
                     q.contains("observed_order") ? num(q["observed_order"]) : "-"});
  if (!frows.empty())
    d.table({"situation", "refinement", "nodes", "fine nodes", "max |V - V_fine| at nodes",
             "observed order"},
            frows);
  d.figure("fig_convergence.png", "Residual history (sup-norm change per sweep)");
  if (r.contains("budget")) {
    // One row per situation: every error of the chain, in the units of V (d_H in state units).
    d.heading(2, "5. Error budget");
    d.para(num(r["budget"]["note"]) + ".");
    const auto get = [](const json& o, const char* a, const char* b) {
      return o.contains(a) && o[a].is_object() && o[a].contains(b) ? num(o[a][b]) : std::string("-");
    };
    std::vector<std::vector<std::string>> brows;
    for (const auto& q : r["budget"]["situations"])
      brows.push_back({num(q["situation"]),
                       q["solve"].contains("estimate") ? num(q["solve"]["estimate"]) : "-",
                       get(q, "solve", "order"), get(q, "interpolation", "multilinear_max"),
                       get(q, "interpolation", "simplex_max"), get(q, "interpolation", "bound_max"),
                       get(q, "compression_file", "tolerance"), get(q, "compression_file", "measured_max_error"),
                       get(q, "compression_study", "tolerance"), get(q, "compression_study", "node_max"),
                       get(q, "attainable", "hausdorff"), get(q, "attainable", "bound"),
                       decision_cell(q, "raw", "exact"), decision_cell(q, "compressed", "exact"),
                       decision_cell(q, "compressed", "raw")});
    d.table({"situation", "solve error (est.)", "order", "interp. multilinear max", "interp. simplex max",
             "Prop. 3 bound", "file tolerance", "file measured", "study tolerance", "study node max",
             "d_H measured", "Prop. 2 bound", "argmin changes raw/exact", "compressed/exact",
             "compressed/raw"},
            brows);
    for (const auto& q : r["budget"]["situations"])
      if (q["solve"].contains("note"))
        d.para("Situation " + num(q["situation"]) + ": no solve-error estimate: " + num(q["solve"]["note"]));
    // The decision row in full: which tables, how many states, the rate and |dJ| per pair.
    std::vector<std::vector<std::string>> drows;
    for (const auto& q : r["budget"]["situations"])
      if (q.contains("decision"))
        for (const auto& p : q["decision"]["pairs"])
          drows.push_back({num(q["situation"]), num(p["a"]) + " / " + num(p["b"]),
                           num(q["decision"]["states_used"]) + "/" + num(q["decision"]["states_sampled"]),
                           num(p["changed"]), num(p["rate"]), num(p["dj_max"]), num(p["dj_mean"])});
    if (!drows.empty()) {
      d.para("AS-MPC decisions: the runtime controller's step (hjt_asmpc_step, multilinear, cloud of "
             "constant controls from the stored model) from the same random states with each table; "
             "a change is another argmin point, |dJ| the difference of the steps' minima J. "
             "States in the target (V <= 0) are left out. Exact: the interpolation study's refined "
             "solve; raw: the table as solved; compressed: the file's table when stored lossy, else "
             "the raw one compressed at --tol-fraction x the solve-error estimate.");
      for (const auto& q : r["budget"]["situations"])
        if (q.contains("decision"))
          d.para("Situation " + num(q["situation"]) + ": Delta = " + num(q["decision"]["horizon"]) +
                 " s, levels " + num(q["decision"]["levels"]) + "; exact: " +
                 num(q["decision"]["tables"]["exact"]) + "; raw: " + num(q["decision"]["tables"]["raw"]) +
                 "; compressed: " + num(q["decision"]["tables"]["compressed"]) + ".");
      d.table({"situation", "tables", "states used", "argmin changes", "rate", "max |dJ|", "mean |dJ|"}, drows);
    }
    for (const auto& q : r["budget"]["situations"])
      d.figure("fig_budget_s" + num(q["situation"]) + ".png",
               "Error budget of situation " + num(q["situation"]) + " (log scale)");
  }
  if (r.contains("closed_loop")) {  // `--closed-loop`: the seed's Proposition 1
    d.heading(2, "6. Closed loop (Proposition 1)");
    const json& cl = r["closed_loop"];
    if (cl.contains("note")) d.para(cl["note"]);
    if (!cl["rows"].empty())
      d.para("AS-MPC (runtime controller, cloud of constant controls, levels " + num(cl["levels"]) +
             ") on situation " + num(cl["situation"]) + " from " + num(cl["starts"]) +
             " starts, the plant the model's RK4 dynamics, until the target " + num(cl["target"]) +
             " is reached (the last step cut at the crossing). Ratio: sum_k J_k / V(x0), which "
             "Proposition 1 (i) says tends to 1 as Delta shrinks; step gap: mean "
             "|J_k - (V(x_k) - V(x_k+1))| / Delta, the per-step distance to the optimal process's "
             "cost as the table measures it (ii).");
    std::vector<std::vector<std::string>> lrows;
    for (const auto& q : cl["rows"])
      lrows.push_back({num(q["delta"]), num(q["cloud_points"]),
                       num(q["reached"]) + "/" + num(q["runs"]), num(q["mean_ratio"]),
                       num(q["min_ratio"]), num(q["max_ratio"]), num(q["mean_step_gap"])});
    d.table({"Delta [s]", "cloud points", "reached", "mean ratio", "min ratio", "max ratio",
             "step gap"},
            lrows);
    d.figure("fig_closed_loop.png",
             "Closed-loop cost / V(x0) vs Delta, and per-step costs against the table's value drops");
  }
  write_file(dir / "report.md", d.md());
  write_file(dir / "report.html", d.html("hjtab report"));
}

}  // namespace hjtab::cli
