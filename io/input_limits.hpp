// The limits every reader puts on its input (docs/file-formats.md, "Limits"). A hostile file
// must be refused with one InputError in time and memory proportional to its size, never by
// exhausting the machine; each limit is far above what a real problem, map or plan needs.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace omnitraj {

// ---- every JSON file (io/json_file.hpp)
inline constexpr std::size_t kMiB = std::size_t{1} << 20;
inline constexpr std::size_t kMaxJsonFileBytes = 64 * kMiB;  // problem and map files
// Trajectory files carry up to 200001 samples of ~0.8 kB, parsed but not kept, and up to
// 100,000 pieces of ~1.3 kB: some 300 MB at most.
inline constexpr std::size_t kMaxTrajectoryFileBytes = 1024 * kMiB;
// Containers inside containers; the deepest real file (a trajectory's coefficients) needs 4.
inline constexpr int kMaxJsonDepth = 64;
// Values a document may keep in memory (each costs 16 to ~100 bytes once parsed): a bound on
// the memory of a file of many tiny values, whatever its fields.
inline constexpr std::size_t kMaxJsonValues = 2'000'000;
// Trajectory pieces take ~60 values each (order 4).
inline constexpr std::size_t kMaxTrajectoryJsonValues = 8'000'000;

// ---- problem files (io/problem_reader.hpp)
inline constexpr std::size_t kMaxPolytopes = 10'000;
inline constexpr std::size_t kMaxPlanesPerPolytope = 1'000;
inline constexpr std::size_t kMaxTerms = 1'000;
inline constexpr std::size_t kMaxShapeVertices = 1'000;
inline constexpr std::size_t kMaxPlugins = 64;
// Names of terms, attitude maps and solvers (messages quote them).
inline constexpr std::size_t kMaxNameLength = 256;

// ---- trajectory files (io/trajectory_reader.hpp)
inline constexpr int kMaxTrajectoryPieces = 100'000;
inline constexpr std::size_t kMaxTrajectorySamples = 200'001;  // what the writer may write

// ---- map files and point clouds (frontend/)
inline constexpr std::size_t kMaxMapObstacles = 100'000;  // cylinders + rings + boxes
// A mesh's triangles (a map's "mesh", a mesh file): a building scanned at centimetres has a
// few million; each costs ~80 bytes in the map and the BVH of the check.
inline constexpr std::size_t kMaxMeshFaces = 5'000'000;
inline constexpr std::size_t kMaxMeshFileBytes = 2048 * kMiB;
// An OctoMap's occupied leaves, each a box of the map.
inline constexpr std::size_t kMaxOctreeLeaves = 5'000'000;
// An OctoMap's nodes of any kind (inner, free, occupied): liboctomap holds each in 16 to ~100
// bytes, so this bounds its tree at about 1.5 GB; the largest public maps have a few million.
inline constexpr std::size_t kMaxOctreeNodes = 16'000'000;
// The most those nodes take in a file (8 bytes each in a ColorOcTree .ot), with room to spare;
// the file is read whole before it is checked.
inline constexpr std::size_t kMaxOctreeFileBytes = 256 * kMiB;
inline constexpr std::size_t kMaxOctreeHeaderBytes = 64 * 1024;  // the text before `data`
inline constexpr std::size_t kMaxCloudFileBytes = 1024 * kMiB;
inline constexpr std::size_t kMaxCloudPoints = 10'000'000;
inline constexpr std::size_t kMaxCloudLineBytes = 4096;     // a text cloud's line
inline constexpr std::size_t kMaxPlyHeaderBytes = 64 * 1024;
inline constexpr std::size_t kMaxPlyProperties = 256;       // of the vertex element
// A PCD file's header (frontend/pcd_reader.hpp) and the bytes of one point (its fields' SIZE
// x COUNT summed): a real point with normals, colour and a 308-value descriptor takes ~1.3 kB.
inline constexpr std::size_t kMaxPcdHeaderBytes = 64 * 1024;
inline constexpr std::size_t kMaxPcdFields = 256;
inline constexpr std::size_t kMaxPcdPointBytes = 64 * 1024;
inline constexpr std::size_t kMaxPcdLineBytes = 1024 * 1024;  // an ascii point's line
// binary_compressed data is decompressed whole, so its size is bounded as a file's is.
inline constexpr std::size_t kMaxPcdUncompressedBytes = 1024 * kMiB;

// ---- messages
// A value quoted in a message is cut to this many bytes, so no message repeats a huge input.
inline constexpr std::size_t kMaxQuotedBytes = 80;

// `text` as it may appear in a message: itself when short, else its first kMaxQuotedBytes
// bytes (not splitting a UTF-8 sequence) and "... (N bytes)".
inline std::string capped(std::string_view text, std::size_t max = kMaxQuotedBytes) {
  if (text.size() <= max) return std::string(text);
  std::size_t end = max;
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  return std::string(text.substr(0, end)) + "... (" + std::to_string(text.size()) + " bytes)";
}

}  // namespace omnitraj
