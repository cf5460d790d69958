// What `hjtab build` needs of a level-set situation beyond the solver registry's one table: every
// requested output time from one solve (a time axis "t") and progress in time to go.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "hjtab/hjb/levelset/options.hpp"
#include "hjtab/tables/table.hpp"

namespace hjtab::hjb::levelset {

// The kept times of the situation's [levelset] section when it lists output_times (ascending,
// final_time appended when missing); empty when it lists none (one table, no time axis).
std::vector<double> situation_output_times(const std::string& situation_toml,
                                           const std::string& source);

struct SituationProgress {
  void* context = nullptr;
  void (*on_step)(void* context, double tau, double final_time, std::size_t steps) = nullptr;
};

// One solve of the situation on `grid`; one table per kept time (V, or the time to reach with
// nodes not reached by that time set to the section's `unreached`), each with the summary in its
// metadata, and the summary of the whole solve.
struct SituationTables {
  std::vector<double> times;
  std::vector<Table> tables;
  LevelSetSummary summary;
};
SituationTables solve_situation_tables(const std::string& situation_toml, const std::string& source,
                                       const Grid& grid, const SituationProgress& progress = {});

}  // namespace hjtab::hjb::levelset
