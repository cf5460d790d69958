// --decompose: every rank solves every pending situation together (its slabs of the grid), and
// writes its slabs of each checkpoint and of the final table; rank 0 decides what is left.
#include <chrono>
#include <nlohmann/json.hpp>

#include "hjtab/error.hpp"
#include "hjtab/pipeline/build.hpp"

namespace hjtab::pipeline {

std::size_t build_decomposed(Build& build, hjb::SlabComm& comm, const formats::SlabFileOpener& open,
                             const SlabProgress& on_solved) {
  const hjb::BuildPlan& plan = build.plan();
  const bool root = comm.rank() == 0;
  // Rank 0 decides what is left (resume) and tells the others: one byte per situation.
  std::vector<unsigned char> todo(plan.situations.size(), 1);
  std::size_t resumed = 0;
  std::string why;
  if (root) {
    try {
      const std::vector<bool> have = build.checkpointed();
      for (std::size_t k = 0; k < todo.size(); ++k)
        if (have[k]) {
          todo[k] = 0;
          ++resumed;
        }
    } catch (const std::exception& e) {
      why = e.what();
    }
  }
  // Rank 0's disk error must stop every rank, not leave them waiting in the first solve.
  if (comm.max(why.empty() ? 0.0 : 1.0) > 0.0) {
    if (root) throw Error(ErrorCode::kIo, why);
    throw Error(ErrorCode::kIo, "rank 0 could not create the checkpoint folder");
  }
  comm.broadcast(todo, 0);
  resumed = static_cast<std::size_t>(comm.max(static_cast<double>(resumed)));
  hjb::SlabLayout layout;
  for (std::size_t k = 0; k < todo.size(); ++k) {
    if (!todo[k]) continue;
    const auto start = std::chrono::steady_clock::now();
    const hjb::SlabTable table = build.solve_slab(k, comm, layout);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    build.store_slab(k, comm, open, layout, table);
    if (on_solved) on_solved(k, layout, seconds);
  }
  if (resumed == todo.size())  // nothing solved: the partition of the first situation
    layout = hjb::partition_slabs(plan.grid.axis(0).n, plan.grid.stride(0), comm.rank(),
                                  comm.size(), plan.grid.axis(0).periodic);
  const nlohmann::json extra = {{"ranks", comm.size()},
                                {"distribution", "decompose"},
                                {"decomposition", {{"axis", 0}, {"halo_slabs", layout.halo}}}};
  build.assemble_from_parts(comm, open, layout.begin * layout.slab, layout.owned() * layout.slab,
                            extra.dump());
  return resumed;
}

}  // namespace hjtab::pipeline
