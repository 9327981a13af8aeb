// The checks an OctoMap file passes before liboctomap sees it. liboctomap's readers trust the
// header and recurse once per level on the child bits they read, with no depth limit, so a
// hostile file could overflow the stack or make them allocate without end. This walks the same
// node stream iteratively (an explicit stack, at most 16 levels) and refuses, with one
// InputError naming the file, anything liboctomap would not have written: a missing or garbled
// header, an unknown tree type, a resolution that is not finite and > 0, a tree deeper than 16
// levels, data ending early or going on after the last node, a node count other than the
// header's `size`, more than kMaxOctreeNodes nodes or kMaxOctreeLeaves occupied leaves.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

namespace omnitraj {

enum class OctomapFormat {
  kBinary,  // .bt: "# Octomap OcTree binary file", occupancy as 2 bits per child
  kFull,    // .ot: "# Octomap OcTree file", every node's data
};

// By the name's extension, any case: ".bt" binary, ".ot" full, else none.
std::optional<OctomapFormat> octomap_format(const std::string& path);

inline constexpr int kOctreeDepth = 16;  // liboctomap's trees: leaves at depth 16 at most

struct CheckedOctomap {
  std::string id;            // OcTree, ColorOcTree or OcTreeStamped
  double resolution = 0.0;   // m, the edge of a leaf at depth 16
  std::size_t nodes = 0;     // every node, the root included (the header's `size`)
  std::size_t occupied_leaves = 0;
  // The file rewritten for liboctomap: a header of the checked values (one layout, so that
  // liboctomap's own header parser cannot read it differently) and the checked node stream.
  std::string text;
};

// Checks `bytes` (the whole file; `path` names it in messages) as `format`.
CheckedOctomap check_octomap(const std::string& bytes, OctomapFormat format,
                             const std::string& path);

}  // namespace omnitraj
