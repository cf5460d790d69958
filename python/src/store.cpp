// Store: one TableSet in memory or mapped from a .hjt through the runtime.
#include "store.hpp"

#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjt_layout.h"

namespace hjtab::python {

std::span<const double> Store::values(std::size_t k) const {
  if (k < mapped.size() && mapped[k]) return {mapped[k], set.grid().size()};
  return set.table(k).values;
}

double* Store::writable_values(std::size_t k) {
  if (read_only) return nullptr;
  return set.table(k).values.data();
}

TableSet Store::materialize(std::size_t only) const {
  TableSet out(set.grid(), set.parameter_names());
  out.metadata_json = set.metadata_json;
  out.outside_slope = set.outside_slope;
  for (std::size_t k = 0; k < set.size(); ++k) {
    if (only != static_cast<std::size_t>(-1) && k != only) continue;
    const auto v = values(k);
    Table t(set.grid(), std::vector<double>(v.begin(), v.end()), set.table(k).metadata_json);
    try {
      t.validate();
    } catch (const Error& e) {
      throw Error(e.code(), "situation " + std::to_string(k) + ": " + e.what());
    }
    out.add(set.parameters(k), std::move(t));
  }
  return out;
}

StorePtr store_of(TableSet set, std::string source) {
  auto s = std::make_shared<Store>();
  s->set = std::move(set);
  s->source = std::move(source);
  s->encoded.resize(s->set.size());
  return s;
}

StorePtr load_hjt_store(const std::string& path) {
  auto s = store_of(formats::read_hjt(path), path);
  formats::HjtHandle h = formats::open_hjt(path);
  s->runtime = std::shared_ptr<hjt_table>(h.release(), &hjt_close);
  s->read_only = true;
  s->mapped.assign(s->set.size(), nullptr);
  const hjt_table* t = s->runtime.get();
  for (std::uint32_t i = 0; i < hjt_section_count(t); ++i) {
    hjt_section_view v;
    hjt_section(t, i, &v);
    if (v.type != HJT_SECTION_VALUES || v.codec != HJT_CODEC_RAW_F64) continue;
    s->mapped.at(v.situation) = static_cast<const double*>(v.data);
    // The mapping serves these values: drop the copy read_hjt made.
    std::vector<double>().swap(s->set.table(v.situation).values);
  }
  return s;
}

}  // namespace hjtab::python
