// The PCD reader (frontend/pcd_reader.hpp) and its LZF decompressor (frontend/lzf.hpp):
// clouds written here by a small writer of the test's own (with its own LZF compressor, so
// that decompression is checked against a second implementation) in ascii, binary and
// binary_compressed, read back point for point; and hostile files, each refused with one
// InputError that names the file, the place and the problem.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "frontend/lzf.hpp"
#include "frontend/pcd_reader.hpp"
#include "frontend/point_cloud.hpp"
#include "support/temp_dir.hpp"

namespace omnitraj {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kPath = "cloud.pcd";

// ---- the test's writer -------------------------------------------------------------------

struct TField {
  std::string name;
  char type;  // F, I, U
  int size;
  int count = 1;
};

// Field `f`'s value `k` of point `i`: the cloud's coordinates for x, y, z, made-up values for
// the others (small whole numbers, which every type holds; a constant intensity, so that the
// compressed data has long back-references).
double value(const std::vector<std::array<double, 3>>& cloud, const TField& f, std::size_t i,
             int k) {
  if (f.name == "x") return cloud[i][0];
  if (f.name == "y") return cloud[i][1];
  if (f.name == "z") return cloud[i][2];
  if (f.name == "intensity") return 7.0;
  if (f.name == "_") return 0.0;
  return static_cast<double>((i * 7 + static_cast<std::size_t>(k) * 3 + f.name.size()) % 100);
}

void put(std::string& out, const TField& f, double v) {
  std::uint64_t bits = 0;
  if (f.type == 'F' && f.size == 4) {
    const float x = static_cast<float>(v);
    std::uint32_t b;
    std::memcpy(&b, &x, 4);
    bits = b;
  } else if (f.type == 'F') {
    std::memcpy(&bits, &v, 8);
  } else if (f.type == 'I') {
    const auto s = static_cast<std::int64_t>(v);
    std::memcpy(&bits, &s, 8);
  } else {
    bits = static_cast<std::uint64_t>(v);
  }
  for (int b = 0; b < f.size; ++b) out += static_cast<char>((bits >> (8 * b)) & 0xff);
}

std::string ascii_value(const TField& f, double v) {
  if (f.type != 'F') return fmt::format("{}", static_cast<long long>(v));
  if (std::isnan(v)) return "nan";
  return f.size == 4 ? fmt::format("{:.9g}", static_cast<float>(v)) : fmt::format("{:.17g}", v);
}

struct LzfStats {
  int backrefs = 0, long_backrefs = 0;  // long: a length byte follows the control byte
  std::size_t max_offset = 0;
};

// A greedy LZF compressor: the last position of each 3-byte sequence, matches of 3 to 264
// bytes up to 8192 bytes back, literal runs of at most 32 bytes.
std::string lzf_compress(const std::string& in, LzfStats* stats) {
  std::string out, literal;
  auto flush = [&] {
    for (std::size_t p = 0; p < literal.size(); p += 32) {
      const std::size_t n = std::min<std::size_t>(32, literal.size() - p);
      out += static_cast<char>(n - 1);
      out += literal.substr(p, n);
    }
    literal.clear();
  };
  std::unordered_map<std::uint32_t, std::size_t> last;
  const auto* u = reinterpret_cast<const unsigned char*>(in.data());
  for (std::size_t i = 0; i < in.size();) {
    std::size_t len = 0, back = 0;
    if (i + 3 <= in.size()) {
      const std::uint32_t key = u[i] | u[i + 1] << 8 | u[i + 2] << 16;
      const auto it = last.find(key);
      if (it != last.end() && i - it->second <= 8192) {
        const std::size_t j = it->second;
        while (i + len < in.size() && len < 264 && u[j + len] == u[i + len]) ++len;
        back = i - j;
      }
      last[key] = i;
    }
    if (len < 3) {
      literal += in[i++];
      continue;
    }
    flush();
    const std::size_t l = len - 2, o = back - 1;
    if (l < 7) {
      out += static_cast<char>(l << 5 | o >> 8);
    } else {
      out += static_cast<char>(7 << 5 | o >> 8);
      out += static_cast<char>(l - 7);
      ++stats->long_backrefs;
    }
    out += static_cast<char>(o & 0xff);
    ++stats->backrefs;
    stats->max_offset = std::max(stats->max_offset, back);
    i += len;
  }
  flush();
  return out;
}

std::string le32(std::uint32_t v) {
  std::string s;
  for (int b = 0; b < 4; ++b) s += static_cast<char>((v >> (8 * b)) & 0xff);
  return s;
}

struct Written {
  std::string text;
  LzfStats stats;
};

std::string header(const std::vector<TField>& fields, std::size_t width, std::size_t height,
                   std::size_t points, const std::string& data) {
  std::string names, sizes, types, counts;
  for (const TField& f : fields) {
    names += " " + f.name;
    sizes += fmt::format(" {}", f.size);
    types += fmt::format(" {}", f.type);
    counts += fmt::format(" {}", f.count);
  }
  return fmt::format(
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS{}\nSIZE{}\nTYPE{}\n"
      "COUNT{}\nWIDTH {}\nHEIGHT {}\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {}\nDATA {}\n",
      names, sizes, types, counts, width, height, points, data);
}

Written write_pcd(const std::vector<TField>& fields,
                  const std::vector<std::array<double, 3>>& cloud, const std::string& data,
                  std::size_t width = 0) {
  if (width == 0) width = cloud.size();
  Written w;
  w.text = header(fields, width, cloud.size() / width, cloud.size(), data);
  if (data == "ascii") {
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      std::string line;
      for (const TField& f : fields)
        for (int k = 0; k < f.count; ++k)
          line += (line.empty() ? "" : " ") + ascii_value(f, value(cloud, f, i, k));
      w.text += line + "\n";
    }
  } else if (data == "binary") {
    for (std::size_t i = 0; i < cloud.size(); ++i)
      for (const TField& f : fields)
        for (int k = 0; k < f.count; ++k) put(w.text, f, value(cloud, f, i, k));
  } else {  // binary_compressed: field by field
    std::string raw;
    for (const TField& f : fields)
      for (std::size_t i = 0; i < cloud.size(); ++i)
        for (int k = 0; k < f.count; ++k) put(raw, f, value(cloud, f, i, k));
    const std::string packed = lzf_compress(raw, &w.stats);
    w.text += le32(static_cast<std::uint32_t>(packed.size())) +
              le32(static_cast<std::uint32_t>(raw.size())) + packed;
  }
  return w;
}

std::vector<Vec3> read(const std::string& text) {
  std::istringstream in(text);
  return read_pcd(kPath, in, text.size());
}

// An organised 5 x 4 cloud of irregular coordinates (every bit of a float's mantissa used),
// points 3 and 7 invalid (all NaN, and y alone NaN).
std::vector<std::array<double, 3>> organised_cloud() {
  std::vector<std::array<double, 3>> c;
  for (int i = 0; i < 20; ++i)
    c.push_back({std::sin(i * 1.3) * 12.5, std::cos(i * 0.7) * -3.25 + i, 0.1 * i - 1.0 / 3.0});
  c[3] = {kNaN, kNaN, kNaN};
  c[7][1] = kNaN;
  return c;
}

// The points read must be the valid points written, in order, each exactly as the field's type
// holds it.
void expect_cloud(const std::vector<Vec3>& got, const std::vector<std::array<double, 3>>& cloud,
                  bool as_float) {
  std::vector<Vec3> want;
  for (const auto& p : cloud) {
    if (std::isnan(p[0]) || std::isnan(p[1]) || std::isnan(p[2])) continue;
    auto held = [&](double c) { return as_float ? static_cast<double>(static_cast<float>(c)) : c; };
    want.emplace_back(held(p[0]), held(p[1]), held(p[2]));
  }
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i)
    for (int a = 0; a < 3; ++a)
      EXPECT_EQ(got[i][a], want[i][a])
          << fmt::format("point {} axis {}: {:.17g} read, {:.17g} written", i, a, got[i][a],
                         want[i][a]);
}

// With rgb, intensity, a COUNT 3 field and padding around the coordinates.
std::vector<TField> rich_fields(int coordinate_size) {
  return {{"rgb", 'F', 4},           {"x", 'F', coordinate_size}, {"_", 'U', 1, 3},
          {"y", 'F', coordinate_size}, {"normal", 'F', 4, 3},      {"z", 'F', coordinate_size},
          {"intensity", 'F', 4}};
}

// `text` must be refused with one InputError naming kPath, `where` and a problem containing
// `problem`.
void expect_refused(const std::string& text, const std::string& where, const std::string& problem) {
  try {
    const std::vector<Vec3> pts = read(text);
    ADD_FAILURE() << "accepted (" << pts.size() << " points); expected " << where << ": " << problem;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kPath) << e.what();
    EXPECT_EQ(e.field(), where) << e.what();
    EXPECT_NE(e.problem().find(problem), std::string::npos) << e.what();
  }
}

// ---- valid clouds ------------------------------------------------------------------------

class Encodings : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(Encodings, ReadsEveryValidPointOfAnOrganisedCloudWithExtraFields) {
  const auto [data, size] = GetParam();
  const auto cloud = organised_cloud();
  const Written w = write_pcd(rich_fields(size), cloud, data, 5);
  expect_cloud(read(w.text), cloud, size == 4);
  if (data == "binary_compressed") {  // the stream exercised the decompressor's back-references
    EXPECT_GT(w.stats.backrefs, 0);
    EXPECT_GT(w.stats.long_backrefs, 0);
  }
}

TEST_P(Encodings, ReadsOnlyTheCoordinates) {
  const auto [data, size] = GetParam();
  const auto cloud = organised_cloud();
  const std::vector<TField> xyz = {{"x", 'F', size}, {"y", 'F', size}, {"z", 'F', size}};
  expect_cloud(read(write_pcd(xyz, cloud, data).text), cloud, size == 4);
}

INSTANTIATE_TEST_SUITE_P(Pcd, Encodings,
                         ::testing::Combine(::testing::Values("ascii", "binary",
                                                              "binary_compressed"),
                                            ::testing::Values(4, 8)));

TEST(PcdReader, IntegerCoordinatesOfEverySize) {
  std::vector<std::array<double, 3>> cloud;
  for (int i = 0; i < 30; ++i) cloud.push_back({-100.0 + 7 * i, -30000.0 + 2001 * i, 1.0 * i});
  const std::vector<TField> fields = {{"x", 'I', 1}, {"y", 'I', 2}, {"z", 'U', 8}};
  const std::vector<TField> wide = {{"x", 'I', 8}, {"y", 'I', 4}, {"z", 'U', 2}};
  for (const char* data : {"ascii", "binary", "binary_compressed"}) {
    expect_cloud(read(write_pcd(fields, cloud, data).text), cloud, false);
    expect_cloud(read(write_pcd(wide, cloud, data).text), cloud, false);
  }
}

// 3000 points on a grid with a period of 100 points (400 bytes of x): back-references reach
// past 256 bytes, which takes the control byte's offset bits.
TEST(PcdReader, LargeCompressedCloudWithFarBackReferences) {
  std::vector<std::array<double, 3>> cloud;
  for (int i = 0; i < 3000; ++i) cloud.push_back({0.1 * (i % 100), 0.1 * (i / 100), 2.5});
  const Written w = write_pcd(rich_fields(4), cloud, "binary_compressed", 100);
  EXPECT_GT(w.stats.max_offset, 256u);
  expect_cloud(read(w.text), cloud, true);
}

TEST(PcdReader, OlderHeadersCommentsAndCarriageReturns) {
  // 0.6 and .5 headers have no COUNT or VIEWPOINT; the .5 one no HEIGHT either.
  const std::string v6 =
      "# written by an older PCL\r\nVERSION .6\r\nFIELDS x y z\r\nSIZE 4 4 4\r\nTYPE F F F\r\n"
      "WIDTH 2\r\nHEIGHT 1\r\n# a comment between entries\r\nPOINTS 2\r\nDATA ascii\r\n"
      "1 2 3\r\n\r\n4.5 -5 6e1\r\n";
  const std::vector<Vec3> a = read(v6);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[1], Vec3(4.5, -5.0, 60.0));
  const std::string v5 =
      "VERSION .5\nFIELDS z y x\nSIZE 8 8 8\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3";
  const std::vector<Vec3> b = read(v5);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0], Vec3(3.0, 2.0, 1.0));
}

TEST(PcdReader, ReadPointCloudPicksPcdByExtensionInAnyCase) {
  testing::TempDir dir;
  const auto cloud = organised_cloud();
  for (const char* name : {"scan.pcd", "SCAN.PCD", "Scan.Pcd"}) {
    const std::string path = dir.file(name);
    std::ofstream(path, std::ios::binary) << write_pcd(rich_fields(4), cloud, "binary", 5).text;
    expect_cloud(read_point_cloud(path), cloud, true);
  }
  // Every point invalid: no cloud to plan in.
  const std::string empty = dir.file("invalid.pcd");
  std::ofstream(empty, std::ios::binary)
      << write_pcd({{"x", 'F', 4}, {"y", 'F', 4}, {"z", 'F', 4}},
                   {{kNaN, kNaN, kNaN}, {kNaN, 1.0, 2.0}}, "binary")
             .text;
  try {
    read_point_cloud(empty);
    ADD_FAILURE() << "an all-NaN cloud was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), empty);
    EXPECT_EQ(e.problem(), "holds no points");
  }
}

// ---- the decompressor against hand-made streams ------------------------------------------

std::string decompress(const std::vector<unsigned char>& in, std::size_t out_size) {
  std::string out(out_size, '?');
  lzf_decompress(in.data(), in.size(), reinterpret_cast<unsigned char*>(out.data()), out_size,
                 "f", "lzf");
  return out;
}

void expect_corrupt(const std::vector<unsigned char>& in, std::size_t out_size,
                    const std::string& problem) {
  try {
    decompress(in, out_size);
    ADD_FAILURE() << "accepted; expected " << problem;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "lzf");
    EXPECT_NE(e.problem().find(problem), std::string::npos) << e.what();
  }
}

TEST(Lzf, LiteralsShortAndLongOverlappingBackReferences) {
  // "abc", 3 bytes from 3 back, 12 bytes from 1 back (overlapping: a run of 'c').
  EXPECT_EQ(decompress({0x02, 'a', 'b', 'c', 0x20, 0x02, 0xE0, 0x03, 0x00}, 18),
            "abcabc" + std::string(12, 'c'));
  // An offset with high bits: 300 literal bytes, then 4 bytes from 300 back.
  std::vector<unsigned char> in;
  std::string want;
  for (int run = 0; run < 10; ++run) {
    in.push_back(29);
    for (int k = 0; k < 30; ++k) in.push_back(static_cast<unsigned char>(run * 30 + k)), want += static_cast<char>(run * 30 + k);
  }
  const unsigned o = 300 - 1;
  in.insert(in.end(), {static_cast<unsigned char>(2 << 5 | o >> 8), static_cast<unsigned char>(o & 0xff)});
  want += want.substr(0, 4);
  EXPECT_EQ(decompress(in, want.size()), want);
}

TEST(Lzf, CorruptStreamsAreRefused) {
  expect_corrupt({0x00, 'a', 0x20, 0x01}, 10, "before the start of the output");
  expect_corrupt({0x20, 0x00}, 10, "before the start of the output");  // nothing written yet
  expect_corrupt({0x03, 'a', 'b', 'c', 'd'}, 3, "writes past the 3 uncompressed bytes");
  expect_corrupt({0x00, 'a', 0xE0, 0xFF, 0x00}, 20, "writes past the 20 uncompressed bytes");
  expect_corrupt({0x05, 'a', 'b'}, 10, "the literal run at byte 0 needs 6 bytes, 2 are left");
  expect_corrupt({0x00, 'a', 0x20}, 10, "ends inside the back-reference at byte 2");
  expect_corrupt({0x00, 'a', 0xE0}, 10, "ends inside the back-reference at byte 2");
  expect_corrupt({0x00, 'a', 0xE0, 0x01}, 10, "ends inside the back-reference at byte 2");
  expect_corrupt({0x01, 'a', 'b'}, 3, "decompresses to 2 bytes, not the 3 declared");
  expect_corrupt({}, 1, "decompresses to 0 bytes, not the 1 declared");
}

// ---- hostile files -----------------------------------------------------------------------

const std::vector<TField> kXyz = {{"x", 'F', 4}, {"y", 'F', 4}, {"z", 'F', 4}};

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(PcdHostile, TruncatedDataInEachEncoding) {
  const auto cloud = organised_cloud();
  const std::string ascii = write_pcd(kXyz, cloud, "ascii").text;
  // The last two lines gone; then the last line cut in the middle of its values.
  std::string cut = ascii.substr(0, ascii.size() - 1);
  cut = cut.substr(0, cut.rfind('\n') + 1);
  cut = cut.substr(0, cut.rfind('\n', cut.size() - 2) + 1);
  expect_refused(cut, "point 18", "the file ends early (20 points declared)");
  expect_refused(ascii.substr(0, ascii.rfind(' ')), "point 19", "has 2 values, the header declares 3");

  const std::string binary = write_pcd(kXyz, cloud, "binary").text;
  expect_refused(binary.substr(0, binary.size() - 5), "header",
                 "declares 20 points of 12 bytes, but the 235 bytes after the header hold at most 19");

  const Written packed = write_pcd(kXyz, cloud, "binary_compressed");
  const std::string& c = packed.text;
  const std::size_t stream = c.size() - (c.find("DATA binary_compressed\n") + 23) - 8;
  expect_refused(c.substr(0, c.size() - 3), "binary_compressed data",
                 fmt::format("declares {} compressed bytes, but {} follow the sizes", stream,
                             stream - 3));
  expect_refused(c.substr(0, c.find("DATA binary_compressed\n") + 23 + 5), "header",
                 "declares 20 points of 12 bytes, but the 5 bytes after the header hold at most 0");
}

TEST(PcdHostile, MorePointsDeclaredThanTheFileHolds) {
  const auto cloud = organised_cloud();
  for (const char* data : {"ascii", "binary", "binary_compressed"}) {
    std::string text = write_pcd(kXyz, cloud, data).text;
    text = replaced(replaced(text, "WIDTH 20", "WIDTH 1000000"), "POINTS 20", "POINTS 1000000");
    expect_refused(text, "header", "declares 1000000 points of");
  }
}

TEST(PcdHostile, ABillionPointsInAHundredBytes) {
  const std::string text =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1000000000\nHEIGHT 1\n"
      "POINTS 1000000000\nDATA binary\n";
  ASSERT_LT(text.size(), 120u);
  expect_refused(text, "header", "declares 1000000000 points, more than the 10000000");
}

TEST(PcdHostile, PointsMustBeWidthTimesHeight) {
  const std::string text = write_pcd(kXyz, organised_cloud(), "binary", 5).text;
  expect_refused(replaced(text, "POINTS 20", "POINTS 19"), "POINTS",
                 "is 19, but WIDTH x HEIGHT is 5 x 4");
  // A product past 64 bits is no way around it.
  expect_refused(replaced(replaced(text, "WIDTH 5", "WIDTH 4294967296"), "HEIGHT 4",
                          "HEIGHT 4294967296"),
                 "POINTS", "is 20, but WIDTH x HEIGHT is 4294967296 x 4294967296");
}

TEST(PcdHostile, MissingOrRepeatedCoordinates) {
  const std::string text = write_pcd(kXyz, organised_cloud(), "ascii").text;
  expect_refused(replaced(text, "FIELDS x y z", "FIELDS x y intensity"), "FIELDS",
                 "has no z (x, y and z are needed)");
  expect_refused(replaced(text, "FIELDS x y z", "FIELDS a y z"), "FIELDS", "has no x");
  expect_refused(replaced(text, "FIELDS x y z", "FIELDS x y x"), "FIELDS", "names x twice");
  expect_refused(replaced(text, "COUNT 1 1 1", "COUNT 1 3 1"), "COUNT", "y has 3 values");
}

TEST(PcdHostile, SizeTypeCountLengthsMustMatchFields) {
  const std::string text = write_pcd(kXyz, organised_cloud(), "binary").text;
  expect_refused(replaced(text, "SIZE 4 4 4", "SIZE 4 4"), "SIZE", "has 2 entries, FIELDS has 3");
  expect_refused(replaced(text, "TYPE F F F", "TYPE F F F F"), "TYPE",
                 "has 4 entries, FIELDS has 3");
  expect_refused(replaced(text, "COUNT 1 1 1", "COUNT 1"), "COUNT", "has 1 entries, FIELDS has 3");
  expect_refused(replaced(text, "SIZE 4 4 4", "SIZE 4 3 4"), "SIZE",
                 "entry 2 (field y) is '3', not 1, 2, 4 or 8");
  expect_refused(replaced(text, "TYPE F F F", "TYPE F D F"), "TYPE",
                 "entry 2 (field y) is 'D', not F, I or U");
  expect_refused(replaced(text, "COUNT 1 1 1", "COUNT 1 1 0"), "COUNT",
                 "entry 3 (field z) is '0', not a whole number from 1 to 65536");
  expect_refused(replaced(text, "SIZE 4 4 4", "SIZE 4 4 2"), "TYPE",
                 "z is F of 2 bytes; a coordinate's F has 4 or 8");
  expect_refused(replaced(replaced(text, "FIELDS x y z", "FIELDS x y z big"), "SIZE 4 4 4",
                          "SIZE 4 4 4 8"),
                 "TYPE", "has 3 entries, FIELDS has 4");
}

TEST(PcdHostile, APointTooLargeIsRefusedBeforeItsRecordsAreRead) {
  std::string text = write_pcd(kXyz, organised_cloud(), "binary").text;
  text = replaced(text, "FIELDS x y z", "FIELDS x y z descriptor");
  text = replaced(text, "SIZE 4 4 4", "SIZE 4 4 4 8");
  text = replaced(text, "TYPE F F F", "TYPE F F F F");
  text = replaced(text, "COUNT 1 1 1", "COUNT 1 1 1 9000");
  expect_refused(text, "header", "a point takes more than 65536 bytes");
}

TEST(PcdHostile, MalformedHeaders) {
  const std::string text = write_pcd(kXyz, organised_cloud(), "binary").text;
  expect_refused(replaced(text, "DATA binary", "DATA binary_lz4"), "DATA",
                 "'binary_lz4' is not ascii, binary or binary_compressed");
  expect_refused(replaced(text, "VERSION 0.7", "VERSION 2"), "VERSION", "'2' is not 0.5, 0.6 or 0.7");
  expect_refused(replaced(text, "WIDTH 20", "WIDTH -20"), "WIDTH", "'-20' is not a whole number");
  expect_refused(replaced(text, "WIDTH 20", "WIDTH 20 1"), "WIDTH", "expects one value, has 2");
  expect_refused(replaced(text, "VIEWPOINT 0 0 0 1 0 0 0", "VIEWPOINT 0 0 0 1 0 0"), "VIEWPOINT",
                 "expects 7 finite numbers");
  expect_refused(replaced(text, "HEIGHT 1\n", "HEIGHT 1\nPOINTS 20\n"), "POINTS", "appears twice");
  expect_refused(replaced(text, "HEIGHT 1\n", "HEIGHT 1\nCOLOR red\n"), "header line 9",
                 "'COLOR' is not a PCD header entry");
  expect_refused(replaced(text, "POINTS 20\n", ""), "header", "has no POINTS line");
  expect_refused(text.substr(0, text.find("DATA")), "header", "ends before its DATA line");
  expect_refused("", "header", "ends before its DATA line");
  expect_refused("ply\nformat ascii 1.0\n", "header line 1", "'ply' is not a PCD header entry");
  expect_refused("# " + std::string(70000, 'c') + "\n" + text, "header",
                 "is longer than 65536 bytes");
}

TEST(PcdHostile, BadCoordinates) {
  std::vector<std::array<double, 3>> cloud = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  cloud[2][1] = std::numeric_limits<double>::infinity();
  for (const char* data : {"ascii", "binary", "binary_compressed"})
    expect_refused(write_pcd(kXyz, cloud, data).text, "point 2", "coordinates must be finite (y is inf)");
  const std::string ascii = write_pcd(kXyz, {{1, 2, 3}, {4, 5, 6}}, "ascii").text;
  expect_refused(replaced(ascii, "\n4 5 6", "\n4 five 6"), "point 1", "y 'five' is not a number");
  expect_refused(replaced(ascii, "\n4 5 6", "\n4 5 6 7"), "point 1", "has 4 values, the header declares 3");
}

TEST(PcdHostile, CorruptCompressedData) {
  const auto cloud = organised_cloud();
  const std::string good = write_pcd(kXyz, cloud, "binary_compressed").text;
  const std::size_t data = good.find("DATA binary_compressed\n") + 23;
  const std::string head = good.substr(0, data);
  const std::string stream = good.substr(data + 8);
  // The uncompressed size is not what the points take.
  expect_refused(head + le32(static_cast<std::uint32_t>(stream.size())) + le32(241) + stream,
                 "binary_compressed data",
                 "declares 241 uncompressed bytes, but 20 points of 12 bytes take 240");
  // A compressed size no LZF stream could expand to the records.
  expect_refused(head + le32(2) + le32(240) + stream, "binary_compressed data",
                 "2 compressed bytes cannot hold 240 (LZF expands at most 88-fold)");
  // A stream whose first run is a back-reference: before the start of the output.
  std::string early = stream;
  early[0] = static_cast<char>(0x20), early[1] = 0;
  expect_refused(head + good.substr(data, 8) + early, "binary_compressed data",
                 "the back-reference at byte 0 reaches 1 bytes back, before the start");
  // Eight literal runs of 32 bytes: the eighth would write past the 240 bytes declared.
  std::string over;
  for (int run = 0; run < 8; ++run) over += static_cast<char>(31) + std::string(32, 'o');
  expect_refused(head + le32(static_cast<std::uint32_t>(over.size())) + le32(240) + over,
                 "binary_compressed data",
                 "the literal run at byte 231 writes past the 240 uncompressed bytes declared");
  // A valid stream of fewer bytes than declared.
  std::string raw_short(100, 'x');
  LzfStats stats;
  const std::string short_stream = lzf_compress(raw_short, &stats);
  expect_refused(head + le32(static_cast<std::uint32_t>(short_stream.size())) + le32(240) +
                     short_stream,
                 "binary_compressed data", "decompresses to 100 bytes, not the 240 declared");
}

// The seed files of fuzz/corpus/cloud_reader: seed-* are clouds of three valid points (one NaN
// point dropped), hostile-* are refused at the place the table names.
TEST(PcdCorpus, SeedsAreReadAndHostileFilesRefused) {
  const char* source = std::getenv("OMNITRAJ_SOURCE_DIR");
  const std::filesystem::path root =
      source && *source ? std::filesystem::path(source)
                        : std::filesystem::path(__FILE__).parent_path().parent_path();
  const std::filesystem::path dir = root / "fuzz" / "corpus" / "cloud_reader";
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
  const std::map<std::string, std::string> refused_at = {
      {"hostile-billion-points.pcd", "header"},
      {"hostile-truncated-binary.pcd", "header"},
      {"hostile-lzf-before-start.pcd", "binary_compressed data"},
      {"hostile-size-mismatch.pcd", "SIZE"}};
  int seeds = 0, hostile = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("seed-", 0) == 0) {
      ++seeds;
      EXPECT_EQ(read_point_cloud(entry.path().string()).size(), 3u) << name;
    } else {
      ++hostile;
      ASSERT_TRUE(refused_at.count(name)) << "a corpus file this test does not know: " << name;
      try {
        read_point_cloud(entry.path().string());
        ADD_FAILURE() << name << " was accepted";
      } catch (const InputError& e) {
        EXPECT_EQ(e.field(), refused_at.at(name)) << e.what();
      }
    }
  }
  EXPECT_EQ(seeds, 3);
  EXPECT_EQ(hostile, static_cast<int>(refused_at.size()));
}

}  // namespace
}  // namespace omnitraj
