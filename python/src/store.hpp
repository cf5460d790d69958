// The data behind hjtab.Table / hjtab.TableSet: a TableSet plus, for a loaded .hjt, the runtime
// handle (queries and the controller) and zero-copy pointers into its mapping; compressed payloads.
#pragma once
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hjtab/compress/codec.hpp"
#include "hjtab/hjtab.h"
#include "hjtab/tables/table.hpp"

namespace hjtab::python {

struct Store {
  TableSet set;
  std::shared_ptr<hjt_table> runtime;  // a loaded .hjt; null for in-memory sets
  std::vector<const double*> mapped;   // per situation: RAW_F64 values in the mapping
  std::vector<std::optional<compress::Encoded>> encoded;  // per situation, after hjtab.compress
  bool read_only = false;  // loaded .hjt or compressed: views are read-only
  std::string source;      // the file it came from, for messages

  std::size_t size() const { return set.size(); }
  std::span<const double> values(std::size_t k) const;
  double* writable_values(std::size_t k);  // null when read-only
  // A plain TableSet with every value in memory (the mapped ones copied), validated.
  TableSet materialize(std::size_t only = static_cast<std::size_t>(-1)) const;
};

using StorePtr = std::shared_ptr<Store>;

// Opens a .hjt through the runtime: RAW_F64 situations are viewed in the mapping, not copied.
StorePtr load_hjt_store(const std::string& path);
StorePtr store_of(TableSet set, std::string source = "");

}  // namespace hjtab::python
