// Boost.Serialization of TableSet: free save/load with counts checked against the bytes left, so
// a corrupt count cannot ask for a huge allocation; bools travel as integers (UBSan-clean).
#include "hjtab/formats/archive.hpp"

#include <boost/archive/archive_exception.hpp>
#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/archive/text_iarchive.hpp>
#include <boost/archive/text_oarchive.hpp>
#include <boost/archive/xml_iarchive.hpp>
#include <boost/archive/xml_oarchive.hpp>
#include <boost/serialization/array_wrapper.hpp>
#include <boost/serialization/binary_object.hpp>
#include <boost/serialization/nvp.hpp>
#include <boost/serialization/split_free.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/version.hpp>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string_view>
#include <type_traits>

#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "set_description.hpp"

namespace hjtab::formats::detail {
// The stream being loaded, so counts can be checked against the bytes that remain.
struct LoadContext {
  std::istream* in = nullptr;
  std::size_t size = 0;
  std::size_t remaining() const {
    const auto pos = in->tellg();
    return pos < 0 ? 0 : size - std::min(size, static_cast<std::size_t>(pos));
  }
};
thread_local LoadContext load_context;

[[noreturn]] void corrupt(const std::string& what) { throw Error(ErrorCode::kFormat, what); }

void check_count(std::uint64_t n, std::uint64_t limit, const char* field) {
  if (n > limit)
    corrupt(std::string("field '") + field + "' count " + std::to_string(n) + " exceeds " +
            std::to_string(limit));
  if (load_context.in && n > load_context.remaining())
    corrupt(std::string("field '") + field + "' count " + std::to_string(n) +
            " exceeds the bytes left (truncated)");
}
}  // namespace hjtab::formats::detail

BOOST_SERIALIZATION_SPLIT_FREE(hjtab::Axis)
BOOST_SERIALIZATION_SPLIT_FREE(hjtab::TableSet)
BOOST_CLASS_VERSION(hjtab::Axis, 1)
BOOST_CLASS_VERSION(hjtab::TableSet, hjtab::formats::kArchiveVersion)

namespace boost::serialization {

using boost::serialization::make_nvp;
// Last field of a TableSet record: a text archive cut inside a number would otherwise parse.
constexpr std::uint32_t kEndMarker = 0x484A5442u;

// Strings: XML keeps boost's own (parsed text, safe); text and binary archives would resize to
// a corrupt length before reading, so there a checked length precedes the bytes (base64 in text).
template <class Ar>
void save_text(Ar& ar, const char* name, const std::string& s) {
  if constexpr (std::is_same_v<Ar, boost::archive::xml_oarchive>) {
    ar << make_nvp(name, s);
  } else {
    const std::uint64_t n = s.size();
    ar << make_nvp("length", n)
       << make_nvp(name, make_binary_object(const_cast<char*>(s.data()), s.size()));
  }
}

template <class Ar>
void load_text(Ar& ar, const char* name, std::string& s) {
  if constexpr (std::is_same_v<Ar, boost::archive::xml_iarchive>) {
    ar >> make_nvp(name, s);
  } else {
    std::uint64_t n = 0;
    ar >> make_nvp("length", n);
    hjtab::formats::detail::check_count(n, std::uint64_t{1} << 30, name);
    s.assign(static_cast<std::size_t>(n), '\0');
    ar >> make_nvp(name, make_binary_object(s.data(), s.size()));
  }
}

template <class Ar>
void save(Ar& ar, const hjtab::Axis& a, unsigned) {
  const std::uint64_t n = a.n;
  const std::uint32_t periodic = a.periodic ? 1 : 0;
  save_text(ar, "name", a.name);
  ar << make_nvp("lo", a.lo) << make_nvp("hi", a.hi) << make_nvp("n", n)
     << make_nvp("periodic", periodic);
  save_text(ar, "unit", a.unit);
}

template <class Ar>
void load(Ar& ar, hjtab::Axis& a, unsigned version) {
  if (version < 1 || version > 1)
    hjtab::formats::detail::corrupt("Axis record version " + std::to_string(version) +
                           " unsupported (1 expected)");
  std::uint64_t n = 0;
  std::uint32_t periodic = 0;
  load_text(ar, "name", a.name);
  ar >> make_nvp("lo", a.lo) >> make_nvp("hi", a.hi) >> make_nvp("n", n) >>
      make_nvp("periodic", periodic);
  load_text(ar, "unit", a.unit);
  if (periodic > 1)
    hjtab::formats::detail::corrupt("field 'periodic' = " + std::to_string(periodic) + ", expected 0 or 1");
  if (n > (std::uint64_t{1} << 30))
    hjtab::formats::detail::corrupt("field 'n' = " + std::to_string(n) + ", expected 2 .. 2^30");
  a.n = static_cast<std::size_t>(n);
  a.periodic = periodic != 0;
}

template <class Ar>
void save(Ar& ar, const hjtab::TableSet& set, unsigned) {
  const std::uint64_t ndim = set.grid().ndim(), npar = set.parameter_names().size(),
                      nsit = set.size();
  ar << make_nvp("ndim", ndim);
  for (const auto& a : set.grid().axes()) ar << make_nvp("axis", a);
  ar << make_nvp("parameter_count", npar);
  for (const auto& s : set.parameter_names()) save_text(ar, "parameter_name", s);
  ar << make_nvp("situation_count", nsit);
  for (std::size_t k = 0; k < set.size(); ++k) {
    ar << make_nvp("parameters", make_array(set.parameters(k).data(), set.parameters(k).size()));
    save_text(ar, "table_metadata", set.table(k).metadata_json);
    const auto& v = set.table(k).values;
    ar << make_nvp("values", make_array(v.data(), v.size()));
  }
  const std::uint32_t end = kEndMarker;
  save_text(ar, "metadata", set.metadata_json);
  ar << make_nvp("outside_slope", set.outside_slope) << make_nvp("end_marker", end);
}

template <class Ar>
void load(Ar& ar, hjtab::TableSet& set, unsigned version) {
  using hjtab::formats::detail::check_count;
  if (version < 1 || version > hjtab::formats::kArchiveVersion)
    hjtab::formats::detail::corrupt("TableSet record version " + std::to_string(version) +
                           " is newer than this release reads (1 .. " +
                           std::to_string(hjtab::formats::kArchiveVersion) + ")");
  std::uint64_t ndim = 0, npar = 0, nsit = 0;
  ar >> make_nvp("ndim", ndim);
  check_count(ndim, hjtab::kMaxDims, "ndim");
  std::vector<hjtab::Axis> axes(static_cast<std::size_t>(ndim));
  for (auto& a : axes) ar >> make_nvp("axis", a);
  hjtab::Grid grid(axes);
  ar >> make_nvp("parameter_count", npar);
  check_count(npar, 1024, "parameter_count");
  std::vector<std::string> names(static_cast<std::size_t>(npar));
  for (auto& s : names) load_text(ar, "parameter_name", s);
  hjtab::TableSet out(grid, names);
  ar >> make_nvp("situation_count", nsit);
  check_count(nsit, std::uint64_t{1} << 24, "situation_count");
  // The writer refuses empty sets, so a reader that returned one would hand on a corrupt file.
  if (nsit == 0) hjtab::formats::detail::corrupt("field 'situation_count' = 0, expected at least 1");
  for (std::uint64_t k = 0; k < nsit; ++k) {
    std::vector<double> params(names.size());
    ar >> make_nvp("parameters", make_array(params.data(), params.size()));
    std::string meta;
    load_text(ar, "table_metadata", meta);
    check_count(grid.size(), std::uint64_t{1} << 40, "values");
    std::vector<double> v(grid.size());
    ar >> make_nvp("values", make_array(v.data(), v.size()));
    out.add(std::move(params), hjtab::Table(grid, std::move(v), std::move(meta)));
  }
  std::uint32_t end = 0;
  load_text(ar, "metadata", out.metadata_json);
  ar >> make_nvp("outside_slope", out.outside_slope) >> make_nvp("end_marker", end);
  if (end != kEndMarker)
    hjtab::formats::detail::corrupt("field 'end_marker' = " + std::to_string(end) + ", expected " +
                           std::to_string(kEndMarker) + " (truncated or corrupt)");
  set = std::move(out);
}

}  // namespace boost::serialization

namespace hjtab::formats {

namespace {
constexpr unsigned kFlags = boost::archive::no_codecvt;
}

std::string save_archive_bytes(const TableSet& set, ArchiveKind kind) {
  if (set.size() == 0) throw Error(ErrorCode::kInvalidArgument, "cannot write an empty table set");
  detail::describe_set(set);  // validates the metadata JSON before anything is written
  std::ostringstream os(std::ios::binary);
  {
    switch (kind) {
      case ArchiveKind::kText: {
        boost::archive::text_oarchive ar(os, kFlags);
        ar << boost::serialization::make_nvp("table_set", set);
        break;
      }
      case ArchiveKind::kXml: {
        boost::archive::xml_oarchive ar(os, kFlags);
        ar << boost::serialization::make_nvp("table_set", set);
        break;
      }
      case ArchiveKind::kBinary: {
        boost::archive::binary_oarchive ar(os, kFlags);
        ar << boost::serialization::make_nvp("table_set", set);
        break;
      }
    }
  }
  return os.str();
}

void save_archive(const std::filesystem::path& path, const TableSet& set, ArchiveKind kind) {
  const std::string bytes = save_archive_bytes(set, kind);
  AtomicFile out(path);
  out.write({reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()});
  out.commit();
}

void save_archive(const std::filesystem::path& path, const Table& table, ArchiveKind kind) {
  TableSet set(table.grid, {});
  set.add({}, table);
  save_archive(path, set, kind);
}

TableSet load_archive_bytes(std::span<const unsigned char> bytes, ArchiveKind kind,
                            const std::string& name) {
  std::istringstream is(std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
                        std::ios::binary);
  detail::load_context = {&is, bytes.size()};
  struct Reset {
    ~Reset() { detail::load_context = {}; }
  } reset;
  TableSet set;
  const char* kind_name = kind == ArchiveKind::kText  ? "text"
                          : kind == ArchiveKind::kXml ? "XML"
                                                      : "binary";
  // Boost reads the signature string with a length taken from the input: check it first.
  constexpr std::string_view kSignature = "serialization::archive";
  const std::string_view all(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (kind == ArchiveKind::kText &&
      all.substr(0, 3 + kSignature.size()) != "22 " + std::string(kSignature))
    throw Error(
        ErrorCode::kFormat,
        name + ": not a Boost text archive (signature '22 serialization::archive' missing)");
  if (kind == ArchiveKind::kBinary) {
    const unsigned char len[8] = {22, 0, 0, 0, 0, 0, 0, 0};
    if (bytes.size() < 8 + kSignature.size() || std::memcmp(bytes.data(), len, 8) != 0 ||
        all.substr(8, kSignature.size()) != kSignature)
      throw Error(
          ErrorCode::kFormat,
          name + ": not a Boost binary archive (signature 'serialization::archive' missing)");
  }
  try {
    switch (kind) {
      case ArchiveKind::kText: {
        boost::archive::text_iarchive ar(is, kFlags);
        ar >> boost::serialization::make_nvp("table_set", set);
        break;
      }
      case ArchiveKind::kXml: {
        // xml_iarchive parses the closing tag in its destructor, where an error would terminate.
        std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
        while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
          text.remove_suffix(1);
        constexpr std::string_view kClose = "</boost_serialization>";
        if (text.size() < kClose.size() || text.substr(text.size() - kClose.size()) != kClose)
          detail::corrupt("does not end with " + std::string(kClose) + " (truncated)");
        // Boost 1.74's end-tag check reads past the expected name when a tag is longer (ASan);
        // values still parse in order and every count and value is validated here.
        // Leaving the archive's scope by an exception makes its destructor skip the closing-tag
        // parse (it returns early while one is in flight), which would terminate on text after
        // the last value that is not the closing tag (found by fuzz_archive).
        struct Loaded {};
        try {
          boost::archive::xml_iarchive ar(is, kFlags | boost::archive::no_xml_tag_checking);
          ar >> boost::serialization::make_nvp("table_set", set);
          throw Loaded{};
        } catch (const Loaded&) {
        }
        break;
      }
      case ArchiveKind::kBinary: {
        boost::archive::binary_iarchive ar(is, kFlags);
        ar >> boost::serialization::make_nvp("table_set", set);
        break;
      }
    }
  } catch (const Error& e) {
    throw Error(ErrorCode::kFormat, name + ": " + kind_name + " archive: " + e.what());
  } catch (const boost::archive::archive_exception& e) {
    throw Error(ErrorCode::kFormat, name + ": not a valid hjtab " + std::string(kind_name) +
                                        " archive (" + e.what() + ")");
  } catch (const std::bad_alloc&) {
    throw Error(ErrorCode::kFormat,
                name + ": " + kind_name +
                    " archive asks for more memory than is available (corrupt length)");
  } catch (const std::exception& e) {
    throw Error(ErrorCode::kFormat,
                name + ": " + kind_name + " archive is malformed (" + e.what() + ")");
  }
  return set;
}

TableSet load_archive(const std::filesystem::path& path, ArchiveKind kind) {
  const auto bytes = detail::read_file(path);
  return load_archive_bytes(bytes, kind, path.string());
}

}  // namespace hjtab::formats
