// NPY parsing and encoding (numpy format v1.0-3.0): a strict reader of the header dictionary.
#include <bit>
#include <cstring>
#include <limits>

#include "hjtab/error.hpp"
#include "hjtab/formats/npy.hpp"

namespace hjtab::formats {

namespace {

constexpr unsigned char kMagic[6] = {0x93, 'N', 'U', 'M', 'P', 'Y'};
constexpr std::size_t kMaxHeader = 1u << 20;

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw Error(ErrorCode::kFormat, name + ": " + what);
}

// A cursor over the header dictionary, e.g. {'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }
struct HeaderParser {
  const std::string& s;
  const std::string& name;
  std::size_t i = 0;

  void skip() {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\n' || s[i] == '\t' || s[i] == '\r')) ++i;
  }
  bool eat(char c) {
    skip();
    if (i < s.size() && s[i] == c) {
      ++i;
      return true;
    }
    return false;
  }
  void expect(char c, const char* where) {
    if (!eat(c)) fail(name, std::string("header: expected '") + c + "' " + where + " at offset " + std::to_string(i));
  }
  std::string quoted() {
    skip();
    if (i >= s.size() || (s[i] != '\'' && s[i] != '"')) fail(name, "header: expected a quoted string at offset " + std::to_string(i));
    const char q = s[i++];
    const std::size_t end = s.find(q, i);
    if (end == std::string::npos) fail(name, "header: unterminated string");
    std::string out = s.substr(i, end - i);
    i = end + 1;
    return out;
  }
  bool boolean() {
    skip();
    if (s.compare(i, 4, "True") == 0) { i += 4; return true; }
    if (s.compare(i, 5, "False") == 0) { i += 5; return false; }
    fail(name, "header: 'fortran_order' is not True or False");
  }
  std::vector<std::size_t> tuple() {
    expect('(', "to open 'shape'");
    std::vector<std::size_t> out;
    while (!eat(')')) {
      skip();
      std::size_t v = 0;
      const std::size_t start = i;
      while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
        if (v > (std::numeric_limits<std::size_t>::max() - 9) / 10) fail(name, "header: 'shape' entry overflows");
        v = v * 10 + static_cast<std::size_t>(s[i++] - '0');
      }
      if (i == start) fail(name, "header: 'shape' holds a non-integer at offset " + std::to_string(i));
      out.push_back(v);
      if (out.size() > 32) fail(name, "header: 'shape' has more than 32 dimensions");
      if (!eat(',')) {
        expect(')', "to close 'shape'");
        break;
      }
    }
    return out;
  }
};

void parse_descr(const std::string& d, NpyArray& a, const std::string& name) {
  if (d.size() < 3) fail(name, "header: unsupported descr '" + d + "'");
  const char order = d[0];
  if (order != '<' && order != '>' && order != '|' && order != '=') fail(name, "header: descr '" + d + "' has no byte order");
  a.big_endian = order == '>';
  a.kind = d[1];
  std::size_t size = 0;
  for (std::size_t k = 2; k < d.size(); ++k) {
    if (d[k] < '0' || d[k] > '9' || size > 1u << 20) fail(name, "header: unsupported descr '" + d + "'");
    size = size * 10 + static_cast<std::size_t>(d[k] - '0');
  }
  a.item_size = size;
  const bool ok = (a.kind == 'f' && (size == 4 || size == 8)) ||
                  ((a.kind == 'i' || a.kind == 'u') && (size == 1 || size == 2 || size == 4 || size == 8)) ||
                  (a.kind == 'b' && size == 1) || (a.kind == 'S' && size >= 1);
  if (!ok) fail(name, "header: unsupported descr '" + d + "' (expected <f8, <f4, integers, |b1 or |S<n>)");
}

template <typename T>
T load(const unsigned char* p, bool swap) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap)
    for (std::size_t k = 0; k < sizeof(T) / 2; ++k) std::swap(b[k], b[sizeof(T) - 1 - k]);
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

std::vector<unsigned char> with_header(const std::string& descr, bool fortran,
                                       const std::vector<std::size_t>& shape, int version,
                                       std::size_t data_bytes) {
  if (version < 1 || version > 3) throw Error(ErrorCode::kInvalidArgument, "npy version " + std::to_string(version) + ", expected 1, 2 or 3");
  std::string dict = "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") + ", 'shape': (";
  for (std::size_t k = 0; k < shape.size(); ++k) dict += (k ? ", " : "") + std::to_string(shape[k]);
  dict += shape.size() == 1 ? ",), }" : "), }";
  const std::size_t prefix = version == 1 ? 10 : 12;
  std::size_t total = prefix + dict.size() + 1;
  total = (total + 63) / 64 * 64;
  dict.append(total - prefix - dict.size() - 1, ' ');
  dict += '\n';
  if (version == 1 && dict.size() > 65535) throw Error(ErrorCode::kInvalidArgument, "npy v1 header too long");
  std::vector<unsigned char> out(kMagic, kMagic + 6);
  out.push_back(static_cast<unsigned char>(version));
  out.push_back(0);
  const auto len = static_cast<std::uint32_t>(dict.size());
  out.push_back(static_cast<unsigned char>(len & 0xFF));
  out.push_back(static_cast<unsigned char>((len >> 8) & 0xFF));
  if (version > 1) {
    out.push_back(static_cast<unsigned char>((len >> 16) & 0xFF));
    out.push_back(static_cast<unsigned char>((len >> 24) & 0xFF));
  }
  out.insert(out.end(), dict.begin(), dict.end());
  out.reserve(out.size() + data_bytes);
  return out;
}

template <typename T>
void append_le(std::vector<unsigned char>& out, T v) {
  static_assert(std::endian::native == std::endian::little);
  const auto* p = reinterpret_cast<const unsigned char*>(&v);
  out.insert(out.end(), p, p + sizeof(T));
}

}  // namespace

std::size_t NpyArray::count() const {
  std::size_t n = 1;
  for (auto s : shape) n *= s;
  return n;
}

std::vector<double> NpyArray::to_doubles() const {
  const std::size_t n = count();
  std::vector<double> out(n);
  const bool swap = big_endian;
  for (std::size_t k = 0; k < n; ++k) {
    const unsigned char* p = data.data() + k * item_size;
    double v = 0;
    switch (kind) {
      case 'f': v = item_size == 8 ? load<double>(p, swap) : load<float>(p, swap); break;
      case 'b': v = p[0] != 0; break;
      case 'i':
        v = item_size == 1 ? load<std::int8_t>(p, false) : item_size == 2 ? load<std::int16_t>(p, swap)
            : item_size == 4 ? load<std::int32_t>(p, swap) : static_cast<double>(load<std::int64_t>(p, swap));
        break;
      case 'u':
        v = item_size == 1 ? p[0] : item_size == 2 ? load<std::uint16_t>(p, swap)
            : item_size == 4 ? load<std::uint32_t>(p, swap) : static_cast<double>(load<std::uint64_t>(p, swap));
        break;
      default: throw Error(ErrorCode::kFormat, "npy array of kind 'S' is not numeric");
    }
    out[k] = v;
  }
  if (!fortran_order || shape.size() < 2) return out;
  // Fortran order: element (i0..id) sits at sum i_k * prod_{j<k} n_j.
  std::vector<double> c(n);
  std::vector<std::size_t> idx(shape.size(), 0);
  for (std::size_t ci = 0; ci < n; ++ci) {
    std::size_t fi = 0, stride = 1;
    for (std::size_t k = 0; k < shape.size(); ++k) {
      fi += idx[k] * stride;
      stride *= shape[k];
    }
    c[ci] = out[fi];
    for (std::size_t k = shape.size(); k-- > 0;)
      if (++idx[k] < shape[k]) break;
      else idx[k] = 0;
  }
  return c;
}

std::string NpyArray::to_text() const {
  if (kind != 'S' || count() != 1) throw Error(ErrorCode::kFormat, "npy array is not a single byte string");
  const auto* p = reinterpret_cast<const char*>(data.data());
  return std::string(p, strnlen(p, item_size));
}

NpyArray parse_npy(std::span<const unsigned char> bytes, const std::string& name) {
  if (bytes.size() < 10 || std::memcmp(bytes.data(), kMagic, 6) != 0) fail(name, "not an .npy file (magic \\x93NUMPY missing)");
  const int major = bytes[6];
  if (major < 1 || major > 3) fail(name, "npy version " + std::to_string(major) + "." + std::to_string(bytes[7]) + " unsupported (expected 1.0-3.0)");
  const std::size_t prefix = major == 1 ? 10 : 12;
  if (bytes.size() < prefix) fail(name, "truncated header length");
  std::size_t header_len = bytes[8] | (std::size_t{bytes[9]} << 8);
  if (major > 1) header_len |= (std::size_t{bytes[10]} << 16) | (std::size_t{bytes[11]} << 24);
  if (header_len > kMaxHeader || bytes.size() - prefix < header_len)
    fail(name, "header length " + std::to_string(header_len) + " exceeds the file (" + std::to_string(bytes.size()) + " bytes)");
  const std::string header(reinterpret_cast<const char*>(bytes.data() + prefix), header_len);

  NpyArray a;
  HeaderParser p{header, name};
  bool have_descr = false, have_order = false, have_shape = false;
  p.expect('{', "to open the header");
  while (!p.eat('}')) {
    const std::string key = p.quoted();
    p.expect(':', "after a key");
    if (key == "descr") {
      p.skip();
      if (p.i < header.size() && header[p.i] == '[') fail(name, "header: structured dtypes are not supported");
      parse_descr(p.quoted(), a, name);
      have_descr = true;
    } else if (key == "fortran_order") {
      a.fortran_order = p.boolean();
      have_order = true;
    } else if (key == "shape") {
      a.shape = p.tuple();
      have_shape = true;
    } else {
      fail(name, "header: unknown key '" + key + "'");
    }
    if (!p.eat(',')) {
      p.expect('}', "to close the header");
      break;
    }
  }
  if (!have_descr || !have_order || !have_shape) fail(name, "header lacks 'descr', 'fortran_order' or 'shape'");
  std::size_t n = 1;
  for (auto s : a.shape) {
    if (s != 0 && n > std::numeric_limits<std::size_t>::max() / s / a.item_size) fail(name, "shape overflows");
    n *= s;
  }
  const std::size_t need = n * a.item_size;
  const std::size_t have = bytes.size() - prefix - header_len;
  if (have != need)
    fail(name, "data holds " + std::to_string(have) + " bytes, the shape and descr need " + std::to_string(need) +
                   (have < need ? " (truncated)" : ""));
  const unsigned char* data = bytes.data() + prefix + header_len;
  a.data.assign(data, data + need);
  return a;
}

std::vector<unsigned char> encode_npy(const std::vector<double>& c_values, const std::vector<std::size_t>& shape,
                                      ValueType type, int version, bool fortran_order) {
  const bool f64 = type == ValueType::kFloat64;
  auto out = with_header(f64 ? "<f8" : "<f4", fortran_order && shape.size() > 1, shape, version,
                         c_values.size() * (f64 ? 8 : 4));
  std::vector<double> ordered;
  const std::vector<double>* src = &c_values;
  if (fortran_order && shape.size() > 1) {
    ordered.resize(c_values.size());
    std::vector<std::size_t> idx(shape.size(), 0);
    for (std::size_t ci = 0; ci < c_values.size(); ++ci) {
      std::size_t fi = 0, stride = 1;
      for (std::size_t k = 0; k < shape.size(); ++k) {
        fi += idx[k] * stride;
        stride *= shape[k];
      }
      ordered[fi] = c_values[ci];
      for (std::size_t k = shape.size(); k-- > 0;)
        if (++idx[k] < shape[k]) break;
        else idx[k] = 0;
    }
    src = &ordered;
  }
  for (double v : *src) f64 ? append_le(out, v) : append_le(out, static_cast<float>(v));
  return out;
}

std::vector<unsigned char> encode_npy_int64(const std::vector<long long>& values, const std::vector<std::size_t>& shape) {
  auto out = with_header("<i8", false, shape, 1, values.size() * 8);
  for (long long v : values) append_le(out, static_cast<std::int64_t>(v));
  return out;
}

std::vector<unsigned char> encode_npy_bool(const std::vector<bool>& values) {
  auto out = with_header("|b1", false, {values.size()}, 1, values.size());
  for (bool v : values) out.push_back(v ? 1 : 0);
  return out;
}

std::vector<unsigned char> encode_npy_bytes(const std::string& text) {
  auto out = with_header("|S" + std::to_string(std::max<std::size_t>(text.size(), 1)), false, {}, 1, text.size());
  out.insert(out.end(), text.begin(), text.end());
  if (text.empty()) out.push_back(0);
  return out;
}

}  // namespace hjtab::formats
