// Step 4 of a build: the final TableSet, in memory (one table per situation) or streamed from the
// checkpoints by slabs (no rank holds more than its slab of one situation), and the folder of
// checkpoints removed once the output is in place.
#include <omp.h>

#include <cstring>
#include <nlohmann/json.hpp>

#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/pipeline/build.hpp"

namespace hjtab::pipeline {

namespace fs = std::filesystem;

std::string Build::set_metadata(const std::string& extra_metadata_json) const {
  auto meta = nlohmann::json::parse(plan_.metadata_json);
  meta["situations"] = plan_.situations.size();
  meta["threads"] = options_.threads > 0 ? options_.threads : omp_get_max_threads();
  const auto extra = nlohmann::json::parse(extra_metadata_json);
  for (const auto& [key, value] : extra.items()) meta[key] = value;
  return meta.dump();
}

formats::HjtWriteOptions Build::write_options() const {
  return {options_.float32 ? formats::ValueType::kFloat32 : formats::ValueType::kFloat64,
          options_.command};
}

void Build::remove_parts() const {
  std::error_code ec;
  if (owner_ && !options_.out.empty()) fs::remove_all(parts_dir(), ec);
}

TableSet Build::assemble(std::vector<Table> tables, const std::string& extra_metadata_json) const {
  if (tables.size() != plan_.situations.size())
    throw Error(ErrorCode::kInvalidArgument,
                plan_.source + ": " + std::to_string(tables.size()) + " tables for " +
                    std::to_string(plan_.situations.size()) + " situations");
  TableSet set(plan_.grid, plan_.parameter_names);
  for (std::size_t k = 0; k < tables.size(); ++k)
    set.add(plan_.situations[k].parameters, std::move(tables[k]));
  set.metadata_json = set_metadata(extra_metadata_json);
  set.outside_slope = hjb::set_outside_slope(plan_, set);
  return set;
}

void Build::write(const TableSet& set) const {
  formats::write_hjt(options_.out, set, write_options());
  remove_parts();
}

void Build::assemble_from_parts(hjb::SlabComm& comm, const formats::SlabFileOpener& open,
                                std::size_t first, std::size_t count,
                                const std::string& extra_metadata_json) const {
  const std::size_t n = plan_.situations.size();
  std::vector<formats::PartHead> heads(n);
  std::vector<std::uint64_t> hashes(n);
  // Every rank reads the heads (where its slab lies); a bad part fails every rank alike.
  for (std::size_t k = 0; k < n; ++k) {
    const fs::path path = part_path(k);
    const auto meta = nlohmann::json::parse(
        formats::read_part_head(path, plan_.grid, heads[k]) ? heads[k].situation_metadata : "null");
    if (!meta.is_object() ||
        meta.value("spec_hash", std::string()) != std::to_string(plan_.situations[k].hash))
      throw Error(ErrorCode::kIo, path.string() + ": the checkpoint of situation " +
                                      std::to_string(k) + " is missing or does not match the spec");
    hashes[k] = heads[k].values_hash;
  }
  std::vector<formats::HjtSection> sections;
  if (comm.rank() == 0) {
    formats::HjtSetHead head{plan_.grid, plan_.parameter_names, {}, {}, "{}", 0.0};
    for (std::size_t k = 0; k < n; ++k) {
      head.parameters.push_back(plan_.situations[k].parameters);
      head.situation_metadata.push_back(heads[k].situation_metadata);
    }
    head.metadata_json = set_metadata(extra_metadata_json);
    head.outside_slope = hjb::set_outside_slope(plan_, head.situation_metadata);
    sections = formats::table_set_head_sections(head, write_options());
  }
  CommRelay ranks(comm);
  formats::write_slab_container(
      ranks, open, options_.out, sections, plan_.grid.size(), first, count,
      [&](std::size_t k, std::vector<unsigned char>& out, std::vector<unsigned char>& source) {
        formats::read_bytes(part_path(k), heads[k].values_offset + first * sizeof(double),
                            count * sizeof(double), source);
        if (!options_.float32) {
          out = source;
          return;
        }
        out.resize(count * sizeof(float));
        for (std::size_t i = 0; i < count; ++i) {
          double d;
          std::memcpy(&d, source.data() + i * sizeof d, sizeof d);
          const auto f = static_cast<float>(d);
          std::memcpy(out.data() + i * sizeof f, &f, sizeof f);
        }
      },
      hashes);
  if (comm.rank() == 0) remove_parts();
}

}  // namespace hjtab::pipeline
