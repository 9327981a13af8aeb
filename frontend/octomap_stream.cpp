#include "frontend/octomap_stream.hpp"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/input_limits.hpp"

namespace omnitraj {
namespace {

constexpr std::string_view kBinaryMagic = "# Octomap OcTree binary file";
constexpr std::string_view kFullMagic = "# Octomap OcTree file";

// Bytes of a node's data in an .ot file, before its byte of child bits: what each node type's
// readData reads. OcTreeNode: the log-odds (float). ColorOcTreeNode: the log-odds and r, g, b.
// OcTreeNodeStamped does not override readData, so its timestamp is not in the file.
std::optional<std::size_t> full_node_bytes(std::string_view id) {
  if (id == "OcTree" || id == "OcTreeStamped") return sizeof(float);
  if (id == "ColorOcTree") return sizeof(float) + 3;
  return std::nullopt;
}

struct Header {
  std::string id;
  std::optional<std::uint64_t> size;
  std::optional<double> resolution;
  std::size_t data_begin = 0;  // offset of the first byte after the `data` line
};

std::vector<std::string_view> tokens(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

// The text header, line by line: the magic line, then `id`, `size` and `res` (each once) in
// any order among comments (#) and blank lines, ended by `data`. liboctomap writes exactly
// this; its reader also skips unknown keywords, which are refused here as garbled.
Header read_header(const std::string& bytes, OctomapFormat format, const std::string& path) {
  const std::string_view magic = format == OctomapFormat::kBinary ? kBinaryMagic : kFullMagic;
  const std::string_view other = format == OctomapFormat::kBinary ? kFullMagic : kBinaryMagic;
  const std::string_view all(bytes);
  if (all.empty()) throw InputError(path, "", "is empty (not an OctoMap file)");
  if (all.substr(0, magic.size()) != magic) {
    if (all.substr(0, other.size()) == other)
      throw InputError(path, "header",
                       format == OctomapFormat::kBinary
                           ? "is the header of a full .ot file, not of a binary .bt file: name "
                             "the file .ot"
                           : "is the header of a binary .bt file, not of a full .ot file: name "
                             "the file .bt");
    // An old liboctomap's .bt began with the tree type as a binary int (3), with no text
    // header; liboctomap's own tools convert it.
    const std::string_view legacy_type("\x03\0\0\0", 4);
    if (format == OctomapFormat::kBinary && all.substr(0, 4) == legacy_type)
      throw InputError(path, "header",
                       "is in the binary format of an old liboctomap (no text header), which is "
                       "not read: convert it with octomap's `convert_octree old.bt new.bt`");
    throw InputError(path, "header",
                     fmt::format("does not start with \"{}\" (not an OctoMap {} file)", magic,
                                 format == OctomapFormat::kBinary ? ".bt" : ".ot"));
  }
  Header h;
  std::size_t pos = all.find('\n');
  if (pos == std::string_view::npos)
    throw InputError(path, "header", "ends after its first line (the file is truncated)");
  ++pos;
  int line_number = 1;
  while (true) {
    ++line_number;
    if (pos > kMaxOctreeHeaderBytes)
      throw InputError(path, "header",
                       fmt::format("has no `data` line in its first {} bytes",
                                   kMaxOctreeHeaderBytes));
    const std::size_t end = all.find('\n', pos);
    if (end == std::string_view::npos)
      throw InputError(path, "header",
                       "ends before its `data` line (the file is truncated or not OctoMap)");
    std::string_view line = all.substr(pos, end - pos);
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string where = fmt::format("header line {}", line_number);
    const auto t = tokens(line);
    if (t.empty() || t[0][0] == '#') continue;
    const auto value = [&]() {
      if (t.size() != 2)
        throw InputError(path, where,
                         fmt::format("`{}` must be followed by one value (got '{}')",
                                     capped(t[0]), capped(line)));
      return t[1];
    };
    if (t[0] == "data") {
      if (t.size() != 1)
        throw InputError(path, where, fmt::format("garbled `data` line '{}'", capped(line)));
      h.data_begin = pos;
      break;
    }
    if (t[0] == "id") {
      if (!h.id.empty()) throw InputError(path, where, "`id` appears twice");
      h.id = std::string(value());
    } else if (t[0] == "size") {
      if (h.size) throw InputError(path, where, "`size` appears twice");
      const std::string_view v = value();
      std::uint64_t n = 0;
      for (char c : v) {
        if (c < '0' || c > '9' || n > (UINT64_MAX - 9) / 10)
          throw InputError(path, where,
                           fmt::format("`size` must be a node count (got '{}')", capped(v)));
        n = n * 10 + static_cast<std::uint64_t>(c - '0');
      }
      h.size = n;
    } else if (t[0] == "res") {
      if (h.resolution) throw InputError(path, where, "`res` appears twice");
      const std::string v(value());
      char* stop = nullptr;
      const double r = std::strtod(v.c_str(), &stop);
      if (stop != v.c_str() + v.size())
        throw InputError(path, where, fmt::format("`res` must be a number (got '{}')", capped(v)));
      if (!std::isfinite(r) || !(r > 0.0))
        throw InputError(path, where,
                         fmt::format("`res` must be finite and > 0 (got '{}')", capped(v)));
      h.resolution = r;
    } else {
      throw InputError(path, where, fmt::format("garbled line '{}'", capped(line)));
    }
  }
  if (h.id.empty())
    throw InputError(path, "header",
                     format == OctomapFormat::kBinary
                         ? "has no `id` line (a file of an old liboctomap: re-save it with "
                           "octomap's `convert_octree old.bt new.bt`)"
                         : "has no `id` line");
  if (!full_node_bytes(h.id))
    throw InputError(path, "header",
                     fmt::format("id '{}' is not an occupancy tree that is read (OcTree, "
                                 "ColorOcTree or OcTreeStamped)",
                                 capped(h.id)));
  if (!h.size) throw InputError(path, "header", "has no `size` line");
  if (!h.resolution) throw InputError(path, "header", "has no `res` line");
  if (*h.size > kMaxOctreeNodes)
    throw InputError(path, "header",
                     fmt::format("`size` claims {} nodes, more than the {} allowed", *h.size,
                                 kMaxOctreeNodes));
  return h;
}

// What the walk found.
struct Walk {
  std::size_t nodes = 0, occupied_leaves = 0;
};

// Each step pops one node (its depth) and pushes the children whose data follow in the
// stream, last first, so that the nodes are visited in the order the stream holds them (depth
// first, children 0 to 7); the stack holds at most 7 per level, 16 levels.
using Stack = std::vector<std::uint8_t>;

class Walker {
 public:
  Walker(const std::string& bytes, std::size_t begin, std::uint64_t size, const std::string& path)
      : b_(bytes), pos_(begin), size_(size), path_(path) {}

  // .bt: an inner node is 2 bytes of 2 bits per child (bit 2i and 2i+1 of byte i / 4, for
  // child i): 00 none, 10 (bit 2i set) a free leaf, 01 (bit 2i+1 set) an occupied leaf, 11 a
  // node with children, whose own 2 bytes follow (depth first). The root is always an inner
  // node.
  Walk binary() {
    Stack stack{0};
    count(1);
    while (!stack.empty()) {
      const int depth = stack.back();
      stack.pop_back();
      need(2);
      const auto lo = static_cast<std::uint8_t>(b_[pos_]);
      const auto hi = static_cast<std::uint8_t>(b_[pos_ + 1]);
      const std::size_t at = pos_;
      pos_ += 2;
      const std::uint16_t bits = static_cast<std::uint16_t>(lo | (hi << 8));
      if (bits == 0) {
        // liboctomap would make the root alone one occupied leaf as big as the tree, whatever
        // the writer's tree held; any other node is written so only when it has children.
        throw InputError(path_, "data",
                         depth == 0 ? "the tree is its root alone, which a .bt file cannot say "
                                      "is occupied or free: there is no occupied leaf"
                                    : fmt::format("byte {}: a node marked as having children "
                                                  "has none (garbled data)",
                                                  at));
      }
      std::size_t children = 0;
      for (int i = 7; i >= 0; --i) {
        const int code = (bits >> (2 * i)) & 3;  // bit 2i is the low bit
        if (code == 0) continue;
        ++children;
        if (code == 2) ++walk_.occupied_leaves;
        if (code == 3) {
          // A node with children at depth 16 would have leaves below the octree's last level.
          if (depth + 1 >= kOctreeDepth) too_deep(at, depth + 2);
          stack.push_back(static_cast<std::uint8_t>(depth + 1));
        }
      }
      count(children);
      limit_leaves();
    }
    return finish();
  }

  // .ot: every node is its data (`data_bytes`, the log-odds first) and one byte of child
  // bits (bit i: child i exists), then its children, depth first.
  Walk full(std::size_t data_bytes) {
    Stack stack{0};
    count(1);
    while (!stack.empty()) {
      const int depth = stack.back();
      stack.pop_back();
      need(data_bytes + 1);
      const std::size_t at = pos_;
      float log_odds;
      std::memcpy(&log_odds, b_.data() + pos_, sizeof log_odds);
      if (!std::isfinite(log_odds))
        throw InputError(path_, "data",
                         fmt::format("byte {}: a node's log-odds is not finite", at));
      const auto bits = static_cast<std::uint8_t>(b_[pos_ + data_bytes]);
      pos_ += data_bytes + 1;
      if (bits == 0) {
        // A leaf; occupied by liboctomap's default threshold (probability 0.5, log-odds 0),
        // the one isNodeOccupied applies to a tree read from a file.
        if (log_odds >= 0.0f) ++walk_.occupied_leaves;
        limit_leaves();
        continue;
      }
      if (depth >= kOctreeDepth) too_deep(at, depth + 1);
      std::size_t children = 0;
      for (int i = 7; i >= 0; --i)
        if (bits & (1u << i)) {
          ++children;
          stack.push_back(static_cast<std::uint8_t>(depth + 1));
        }
      count(children);
    }
    return finish();
  }

 private:
  void need(std::size_t n) {
    if (b_.size() - pos_ < n)
      throw InputError(path_, "data",
                       fmt::format("ends at byte {}, inside a node's data (the file is "
                                   "truncated)",
                                   b_.size()));
  }
  // A node at depth 16 is a leaf: children below it claim a level the tree does not have.
  [[noreturn]] void too_deep(std::size_t at, int depth) {
    throw InputError(path_, "data",
                     fmt::format("claims a depth it does not have: the node at byte {} puts "
                                 "nodes at depth {}, below the {} levels of an octree",
                                 at, depth, kOctreeDepth));
  }
  void count(std::size_t n) {
    walk_.nodes += n;
    if (walk_.nodes > size_)  // also bounds the walk: size_ <= kMaxOctreeNodes
      throw InputError(path_, "data",
                       fmt::format("holds more nodes than the {} its header's `size` says",
                                   size_));
  }
  void limit_leaves() {
    if (walk_.occupied_leaves > kMaxOctreeLeaves)
      throw InputError(path_, "data",
                       fmt::format("holds more than {} occupied leaves", kMaxOctreeLeaves));
  }
  Walk finish() {
    if (pos_ != b_.size())
      throw InputError(path_, "data",
                       fmt::format("{} {} follow the tree's last node (which ends at byte {})",
                                   b_.size() - pos_, b_.size() - pos_ == 1 ? "byte" : "bytes",
                                   pos_));
    if (walk_.nodes != size_)
      throw InputError(path_, "data",
                       fmt::format("holds {} nodes, but its header's `size` says {}",
                                   walk_.nodes, size_));
    return walk_;
  }

  const std::string& b_;
  std::size_t pos_;
  std::uint64_t size_;
  const std::string& path_;
  Walk walk_;
};

}  // namespace

std::optional<OctomapFormat> octomap_format(const std::string& path) {
  if (path.size() < 3 || path[path.size() - 3] != '.') return std::nullopt;
  const char a = static_cast<char>(std::tolower(static_cast<unsigned char>(path[path.size() - 2])));
  const char b = static_cast<char>(std::tolower(static_cast<unsigned char>(path[path.size() - 1])));
  if (a == 'b' && b == 't') return OctomapFormat::kBinary;
  if (a == 'o' && b == 't') return OctomapFormat::kFull;
  return std::nullopt;
}

CheckedOctomap check_octomap(const std::string& bytes, OctomapFormat format,
                             const std::string& path) {
  const Header h = read_header(bytes, format, path);
  CheckedOctomap out;
  out.id = h.id;
  out.resolution = *h.resolution;
  // Both writers write no node for an empty tree (and both readers then read none).
  Walk walk;
  if (*h.size == 0) {
    if (h.data_begin != bytes.size())
      throw InputError(path, "data",
                       fmt::format("{} bytes follow a header whose `size` is 0",
                                   bytes.size() - h.data_begin));
  } else {
    Walker walker(bytes, h.data_begin, *h.size, path);
    walk = format == OctomapFormat::kBinary ? walker.binary() : walker.full(*full_node_bytes(h.id));
  }
  out.nodes = walk.nodes;
  out.occupied_leaves = walk.occupied_leaves;
  // The .bt stream is the same for every occupancy tree, and is read into an OcTree.
  const std::string_view magic = format == OctomapFormat::kBinary ? kBinaryMagic : kFullMagic;
  out.text = fmt::format("{}\nid {}\nsize {}\nres {:.17g}\ndata\n", magic,
                         format == OctomapFormat::kBinary ? "OcTree" : h.id, *h.size,
                         out.resolution);
  out.text.append(bytes, h.data_begin, std::string::npos);
  return out;
}

}  // namespace omnitraj
