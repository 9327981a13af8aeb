#include "frontend/pcd_reader.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <system_error>

#include <fmt/format.h>

#include "core/error.hpp"
#include "frontend/lzf.hpp"
#include "io/input_limits.hpp"

namespace omnitraj {
namespace {

struct Field {
  std::string name;
  char type = 'F';          // 'F' (float), 'I' (signed) or 'U' (unsigned)
  std::size_t size = 4;     // bytes of one value
  std::size_t count = 1;    // values
  std::size_t offset = 0;   // bytes before it in a point's record
  std::size_t value = 0;    // values before it on an ascii line
};

struct Header {
  std::vector<Field> fields;
  std::size_t stride = 0;  // bytes of one point
  std::size_t values = 0;  // numbers of one point
  std::uint64_t points = 0;
  std::string data;          // ascii, binary or binary_compressed
  std::array<int, 3> xyz{};  // the fields x, y, z
  std::uintmax_t bytes = 0;  // the header's, through the DATA line's newline
};

using Words = std::vector<std::string>;

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

Words split(const char* p, const char* end) {
  Words words;
  while (true) {
    while (p < end && is_blank(*p)) ++p;
    if (p == end) return words;
    const char* start = p;
    while (p < end && !is_blank(*p)) ++p;
    words.emplace_back(start, p);
  }
}

bool parse_uint(const std::string& s, std::uint64_t& v) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size();
}

// The next line of `in` into `buffer` (whose size bounds it), its length without the '\n' in
// `length` and the bytes it took from the stream in `taken`. False at the end of the input;
// `too_long` when the line does not fit.
bool next_line(std::istream& in, std::vector<char>& buffer, std::size_t& length,
               std::size_t& taken, bool& too_long) {
  in.getline(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  taken = static_cast<std::size_t>(in.gcount());
  too_long = in.fail() && !in.eof() && taken == buffer.size() - 1;
  if (taken == 0 && (in.eof() || in.fail())) return false;
  length = in.eof() || too_long ? taken : taken - 1;  // without the '\n' getline took
  return true;
}

const std::map<std::string, bool>& header_entries() {  // name -> required
  static const std::map<std::string, bool> entries = {
      {"VERSION", true}, {"FIELDS", true}, {"SIZE", true},      {"TYPE", true},  {"COUNT", false},
      {"WIDTH", true},   {"HEIGHT", false}, {"VIEWPOINT", false}, {"POINTS", true}, {"DATA", true}};
  return entries;
}

// The header lines up to DATA, each entry at most once, by name.
std::map<std::string, Words> read_entries(const std::string& path, std::istream& in,
                                          std::uintmax_t& bytes) {
  std::map<std::string, Words> entries;
  std::vector<char> buffer(kMaxPcdHeaderBytes + 1);
  std::size_t length = 0, taken = 0;
  bool too_long = false;
  for (long line = 1;; ++line) {
    const bool got = next_line(in, buffer, length, taken, too_long);
    bytes += taken;
    if (too_long || bytes > kMaxPcdHeaderBytes)
      throw InputError(path, "header", fmt::format("is longer than {} bytes", kMaxPcdHeaderBytes));
    if (!got) throw InputError(path, "header", "ends before its DATA line");
    Words words = split(buffer.data(), buffer.data() + length);
    if (words.empty() || words[0][0] == '#') continue;
    const std::string key = words[0];
    if (!header_entries().count(key))
      throw InputError(path, fmt::format("header line {}", line),
                       fmt::format("'{}' is not a PCD header entry", capped(key)));
    if (entries.count(key)) throw InputError(path, key, "appears twice");
    words.erase(words.begin());
    entries[key] = std::move(words);
    if (key == "DATA") return entries;
  }
}

Header parse_header(const std::string& path, std::istream& in) {
  auto fail = [&](const std::string& where, const std::string& what) {
    throw InputError(path, where, what);
  };
  Header h;
  std::map<std::string, Words> e = read_entries(path, in, h.bytes);
  for (const auto& [name, required] : header_entries())
    if (required && !e.count(name)) fail("header", fmt::format("has no {} line", name));
  auto single = [&](const std::string& key) -> const std::string& {
    if (e[key].size() != 1) fail(key, fmt::format("expects one value, has {}", e[key].size()));
    return e[key][0];
  };
  auto whole = [&](const std::string& key) {
    std::uint64_t v = 0;
    if (!parse_uint(single(key), v))
      fail(key, fmt::format("'{}' is not a whole number >= 0", capped(single(key))));
    return v;
  };

  const std::string& version = single("VERSION");
  if (version != "0.7" && version != ".7" && version != "0.6" && version != ".6" &&
      version != "0.5" && version != ".5")
    fail("VERSION", fmt::format("'{}' is not 0.5, 0.6 or 0.7", capped(version)));

  const Words& names = e["FIELDS"];
  if (names.empty()) fail("FIELDS", "names no field");
  if (names.size() > kMaxPcdFields)
    fail("FIELDS", fmt::format("names {} fields, more than the {} allowed", names.size(),
                               kMaxPcdFields));
  if (!e.count("COUNT")) e["COUNT"] = Words(names.size(), "1");  // optional before 0.7
  for (const char* key : {"SIZE", "TYPE", "COUNT"})
    if (e[key].size() != names.size())
      fail(key, fmt::format("has {} entries, FIELDS has {}", e[key].size(), names.size()));
  for (std::size_t i = 0; i < names.size(); ++i) {
    Field f;
    f.name = names[i];
    const std::string what = fmt::format("entry {} (field {})", i + 1, capped(f.name));
    std::uint64_t size = 0, count = 0;
    if (!parse_uint(e["SIZE"][i], size) || (size != 1 && size != 2 && size != 4 && size != 8))
      fail("SIZE", fmt::format("{} is '{}', not 1, 2, 4 or 8", what, capped(e["SIZE"][i])));
    const std::string& type = e["TYPE"][i];
    if (type != "F" && type != "I" && type != "U")
      fail("TYPE", fmt::format("{} is '{}', not F, I or U", what, capped(type)));
    if (!parse_uint(e["COUNT"][i], count) || count < 1 || count > kMaxPcdPointBytes)
      fail("COUNT", fmt::format("{} is '{}', not a whole number from 1 to {}", what,
                                capped(e["COUNT"][i]), kMaxPcdPointBytes));
    f.type = type[0], f.size = size, f.count = count;
    f.offset = h.stride, f.value = h.values;
    h.stride += f.size * f.count, h.values += f.count;
    if (h.stride > kMaxPcdPointBytes)
      fail("header", fmt::format("a point takes more than {} bytes (SIZE x COUNT summed)",
                                 kMaxPcdPointBytes));
    h.fields.push_back(f);
  }
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    h.xyz[a] = -1;
    for (int i = 0; i < static_cast<int>(h.fields.size()); ++i) {
      if (h.fields[i].name != axes[a]) continue;
      if (h.xyz[a] >= 0) fail("FIELDS", fmt::format("names {} twice", axes[a]));
      h.xyz[a] = i;
    }
    if (h.xyz[a] < 0) fail("FIELDS", fmt::format("has no {} (x, y and z are needed)", axes[a]));
    const Field& f = h.fields[h.xyz[a]];
    if (f.count != 1) fail("COUNT", fmt::format("{} has {} values, a coordinate one", f.name, f.count));
    if (f.type == 'F' && f.size != 4 && f.size != 8)
      fail("TYPE", fmt::format("{} is F of {} bytes; a coordinate's F has 4 or 8", f.name, f.size));
  }

  const std::uint64_t width = whole("WIDTH");
  const std::uint64_t height = e.count("HEIGHT") ? whole("HEIGHT") : 1;  // optional before 0.7
  h.points = whole("POINTS");
  const bool overflow = height != 0 && width > std::numeric_limits<std::uint64_t>::max() / height;
  if (overflow || h.points != width * height)
    fail("POINTS", fmt::format("is {}, but WIDTH x HEIGHT is {} x {}", h.points, width, height));
  if (e.count("VIEWPOINT")) {  // where the sensor was; the points are already in the map's frame
    const Words& v = e["VIEWPOINT"];
    bool ok = v.size() == 7;
    for (std::size_t i = 0; ok && i < v.size(); ++i) {
      double x = 0;
      const auto [end, ec] = std::from_chars(v[i].data(), v[i].data() + v[i].size(), x);
      ok = ec == std::errc() && end == v[i].data() + v[i].size() && std::isfinite(x);
    }
    if (!ok) fail("VIEWPOINT", "expects 7 finite numbers (tx ty tz qw qx qy qz)");
  }
  h.data = single("DATA");
  if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed")
    fail("DATA", fmt::format("'{}' is not ascii, binary or binary_compressed", capped(h.data)));
  return h;
}

// The points must fit in what follows the header (ascii: at least "0 " per value; binary: a
// record per point; compressed: the two sizes and a stream that LZF could expand to the
// records), so a short file claiming millions of points is refused before anything is kept.
void check_fits(const std::string& path, const Header& h, std::uintmax_t left) {
  std::uint64_t per_point = 0, most = 0;
  const char* unit = "bytes";
  if (h.data == "ascii") {
    per_point = 2 * h.values, unit = "values";
    most = (left + 1) / per_point;
  } else if (h.data == "binary") {
    per_point = h.stride;
    most = left / per_point;
  } else {
    per_point = h.stride;
    most = left < 8 ? 0 : (left - 8) * kLzfMaxExpansion / per_point;
  }
  if (h.points > most)
    throw InputError(path, "header",
                     fmt::format("declares {} points of {} {}, but the {} bytes after the header "
                                 "hold at most {}",
                                 h.points, h.data == "ascii" ? h.values : h.stride, unit, left,
                                 most));
}

// The value of type `type` and `size` bytes, little-endian, at `b`.
double decode(const unsigned char* b, char type, std::size_t size) {
  std::uint64_t u = 0;
  for (std::size_t k = 0; k < size; ++k) u |= std::uint64_t{b[k]} << (8 * k);
  if (type == 'F') {
    if (size == 4) {
      const auto bits = static_cast<std::uint32_t>(u);
      float f;
      std::memcpy(&f, &bits, sizeof f);
      return f;
    }
    double d;
    std::memcpy(&d, &u, sizeof d);
    return d;
  }
  if (type == 'U') return static_cast<double>(u);
  if (size < 8 && ((u >> (8 * size - 1)) & 1)) u |= ~std::uint64_t{0} << (8 * size);
  std::int64_t s;
  std::memcpy(&s, &u, sizeof s);
  return static_cast<double>(s);
}

class Points {
 public:
  Points(const std::string& path, const Header& h, CloudSink& sink)
      : path_(path), h_(h), sink_(sink) {}
  // Point `i`: dropped with a NaN coordinate (an organised cloud's invalid point), refused
  // with an infinite one.
  void add(std::uint64_t i, const double (&c)[3]) {
    if (std::isnan(c[0]) || std::isnan(c[1]) || std::isnan(c[2])) return;
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(c[a]))
        throw InputError(path_, fmt::format("point {}", i),
                         fmt::format("coordinates must be finite ({} is {})",
                                     h_.fields[h_.xyz[a]].name, c[a]));
    sink_.add(Vec3(c[0], c[1], c[2]));  // the header's count was accepted: never refused
  }
  std::vector<Vec3> take() { return sink_.finish(); }

 private:
  const std::string& path_;
  const Header& h_;
  CloudSink& sink_;
};

std::vector<Vec3> read_ascii(const std::string& path, std::istream& in, const Header& h, CloudSink& sink) {
  Points pts(path, h, sink);
  std::vector<char> buffer(kMaxPcdLineBytes + 1);
  std::size_t length = 0, taken = 0;
  bool too_long = false;
  for (std::uint64_t i = 0; i < h.points;) {
    const std::string where = fmt::format("point {}", i);
    const bool got = next_line(in, buffer, length, taken, too_long);
    if (too_long)
      throw InputError(path, where, fmt::format("its line is longer than {} bytes", kMaxPcdLineBytes));
    if (!got)
      throw InputError(path, where, fmt::format("the file ends early ({} points declared)", h.points));
    const char* p = buffer.data();
    const char* const end = p + length;
    double c[3] = {0, 0, 0};
    std::size_t k = 0;  // values on the line
    for (;; ++k) {
      while (p < end && is_blank(*p)) ++p;
      if (p == end) break;
      const char* start = p;
      while (p < end && !is_blank(*p)) ++p;
      for (int a = 0; a < 3; ++a) {
        const Field& f = h.fields[h.xyz[a]];
        if (k != f.value) continue;
        const auto [stop, ec] = std::from_chars(start, p, c[a]);
        if (ec != std::errc() || stop != p)
          throw InputError(path, where,
                           fmt::format("{} '{}' is not a number", f.name,
                                       capped(std::string_view(start, p - start))));
        // A float field holds a float: the same value binary data would give.
        if (f.type == 'F' && f.size == 4) c[a] = static_cast<float>(c[a]);
      }
    }
    if (k == 0) continue;  // a blank line
    if (k != h.values)
      throw InputError(path, where, fmt::format("has {} values, the header declares {}", k, h.values));
    pts.add(i++, c);
  }
  if (in.bad()) throw InputError(path, "", "cannot read: read error");
  return pts.take();
}

std::vector<Vec3> read_binary(const std::string& path, std::istream& in, const Header& h, CloudSink& sink) {
  Points pts(path, h, sink);
  // Whole records a megabyte at a time: one read per point would cost more than decoding.
  const std::size_t chunk = std::max<std::size_t>(1, (std::size_t{1} << 20) / h.stride);
  std::vector<unsigned char> buffer(chunk * h.stride);
  for (std::uint64_t i = 0; i < h.points;) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(chunk, h.points - i));
    in.read(reinterpret_cast<char*>(buffer.data()), static_cast<std::streamsize>(n * h.stride));
    const std::size_t got = static_cast<std::size_t>(in.gcount()) / h.stride;
    if (got < n)  // the file shrank after its size was checked
      throw InputError(path, fmt::format("point {}", i + got), "the file ends early");
    for (std::size_t j = 0; j < n; ++j, ++i) {
      const unsigned char* record = buffer.data() + j * h.stride;
      double c[3];
      for (int a = 0; a < 3; ++a) {
        const Field& f = h.fields[h.xyz[a]];
        c[a] = decode(record + f.offset, f.type, f.size);
      }
      pts.add(i, c);
    }
  }
  return pts.take();
}

std::uint32_t le32(const unsigned char* b) {
  return std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 | std::uint32_t{b[2]} << 16 |
         std::uint32_t{b[3]} << 24;
}

// The compressed and uncompressed sizes (uint32 each), then the LZF stream of the records
// laid out field by field: every point's first field, then every point's second, ...
std::vector<Vec3> read_compressed(const std::string& path, std::istream& in, const Header& h,
                                  std::uintmax_t left, CloudSink& sink) {
  const std::string where = "binary_compressed data";
  auto fail = [&](const std::string& what) { throw InputError(path, where, what); };
  unsigned char sizes[8];
  if (left < 8 || !in.read(reinterpret_cast<char*>(sizes), 8))
    fail("the file ends before the compressed and uncompressed sizes");
  const std::uint64_t packed_bytes = le32(sizes), raw_bytes = le32(sizes + 4);
  const std::uint64_t records = h.points * h.stride;
  if (raw_bytes != records)
    fail(fmt::format("declares {} uncompressed bytes, but {} points of {} bytes take {}", raw_bytes,
                     h.points, h.stride, records));
  if (packed_bytes > left - 8)
    fail(fmt::format("declares {} compressed bytes, but {} follow the sizes", packed_bytes,
                     left - 8));
  if (raw_bytes > packed_bytes * kLzfMaxExpansion)
    fail(fmt::format("{} compressed bytes cannot hold {} (LZF expands at most {}-fold)",
                     packed_bytes, raw_bytes, kLzfMaxExpansion));
  if (raw_bytes > kMaxPcdUncompressedBytes)
    fail(fmt::format("decompresses to {} bytes, more than the {} MiB allowed", raw_bytes,
                     kMaxPcdUncompressedBytes / kMiB));
  if (h.points == 0) return {};
  std::vector<unsigned char> packed(static_cast<std::size_t>(packed_bytes));
  if (!in.read(reinterpret_cast<char*>(packed.data()), static_cast<std::streamsize>(packed.size())))
    fail("the file ends early");
  // Not zero-filled: lzf_decompress writes every byte or throws.
  std::unique_ptr<unsigned char[]> raw(new unsigned char[static_cast<std::size_t>(raw_bytes)]);
  lzf_decompress(packed.data(), packed.size(), raw.get(), static_cast<std::size_t>(raw_bytes),
                 path, where);
  Points pts(path, h, sink);
  const unsigned char* column[3];
  for (int a = 0; a < 3; ++a) column[a] = raw.get() + h.points * h.fields[h.xyz[a]].offset;
  for (std::uint64_t i = 0; i < h.points; ++i) {
    double c[3];
    for (int a = 0; a < 3; ++a) {
      const Field& f = h.fields[h.xyz[a]];
      c[a] = decode(column[a] + i * f.size, f.type, f.size);
    }
    pts.add(i, c);
  }
  return pts.take();
}

}  // namespace

std::vector<Vec3> read_pcd(const std::string& path, std::istream& in, std::uintmax_t file_bytes) {
  CloudSink sink(path);
  return read_pcd(path, in, file_bytes, sink);
}

std::vector<Vec3> read_pcd(const std::string& path, std::istream& in, std::uintmax_t file_bytes,
                           CloudSink& sink) {
  const Header h = parse_header(path, in);
  if (!sink.accepts(h.points))
    throw InputError(path, "header", fmt::format("declares {} points, more than the {} a cloud "
                                                 "may have", h.points, kMaxCloudPoints));
  const std::uintmax_t left = file_bytes > h.bytes ? file_bytes - h.bytes : 0;
  check_fits(path, h, left);
  if (h.data == "ascii") return read_ascii(path, in, h, sink);
  if (h.data == "binary") return read_binary(path, in, h, sink);
  return read_compressed(path, in, h, left, sink);
}

}  // namespace omnitraj
