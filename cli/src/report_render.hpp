// Rendering of `hjtab report`: report.json, the matplotlib figures, report.md and a
// self-contained report.html (figures base64-embedded) from the report's JSON.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace hjtab::cli {

// Writes DIR/report.json, DIR/fig_*.png (python), DIR/report.md and DIR/report.html.
// Throws hjtab::Error (kIo) when a file cannot be written or the plot script fails.
void write_report(const std::string& dir, const nlohmann::json& report);

std::string base64(const std::string& bytes);

}  // namespace hjtab::cli
