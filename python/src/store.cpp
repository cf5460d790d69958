// Store: one TableSet in memory or mapped from a .hjt through the runtime.
#include "store.hpp"

#include <unistd.h>

#include <atomic>
#include <filesystem>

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

namespace {

bool archival(std::uint32_t codec) { return codec == HJT_CODEC_ZFP || codec == HJT_CODEC_ZSTD; }

// formats::read_hjt refuses the archival codecs (the runtime does not decode them): decode those
// situations with the compress module into a RAW_F64 copy of the file and read that.
TableSet read_archival(const std::string& path, const hjt_table* t) {
  std::vector<Axis> axes;
  for (std::uint32_t k = 0; k < hjt_ndim(t); ++k) {
    hjt_axis_info a;
    hjt_axis(t, k, &a);
    axes.push_back({a.name, a.lo, a.hi, a.n, a.periodic != 0, a.unit});
  }
  const Grid grid(std::move(axes));
  std::vector<formats::HjtSection> sections;
  for (std::uint32_t i = 0; i < hjt_section_count(t); ++i) {
    hjt_section_view v;
    hjt_section(t, i, &v);
    const auto* p = static_cast<const unsigned char*>(v.data);
    formats::HjtSection sec{v.type, v.codec, v.situation, {p, p + v.length}, v.decoded_length};
    if (v.type == HJT_SECTION_VALUES && archival(v.codec)) {
      const std::vector<double> d = compress::decode(grid, v.codec, sec.payload);
      const auto* b = reinterpret_cast<const unsigned char*>(d.data());
      sec = {v.type, HJT_CODEC_RAW_F64, v.situation, {b, b + d.size() * sizeof(double)}, 0};
    }
    sections.push_back(std::move(sec));
  }
  static std::atomic<unsigned> counter{0};
  const auto tmp =
      std::filesystem::temp_directory_path() /
      ("hjtab-python-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + ".hjt");
  formats::write_container(tmp, sections);
  try {
    TableSet set = formats::read_hjt(tmp);
    std::filesystem::remove(tmp);
    return set;
  } catch (const Error& e) {
    std::filesystem::remove(tmp);
    throw Error(e.code(), path + ": " + e.what());
  }
}

}  // namespace

StorePtr load_hjt_store(const std::string& path) {
  formats::HjtHandle h = formats::open_hjt(path);
  bool any_archival = false;
  for (std::uint32_t i = 0; i < hjt_section_count(h.get()); ++i) {
    hjt_section_view v;
    hjt_section(h.get(), i, &v);
    any_archival = any_archival || (v.type == HJT_SECTION_VALUES && archival(v.codec));
  }
  auto s = store_of(any_archival ? read_archival(path, h.get()) : formats::read_hjt(path), path);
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
