// Point clouds in PCL's PCD format (v0.7; 0.5 and 0.6 headers too), read by hand from the
// format's specification: the header (VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT,
// VIEWPOINT, POINTS, DATA; '#' comments) and the data as ascii, binary (one record per point,
// little-endian) or binary_compressed (LZF, field by field). Only x, y, z are kept; other
// fields are skipped, points with a NaN coordinate (an organised cloud's invalid points) are
// dropped. Every declared size is checked against the file before memory is taken.
#pragma once

#include <cstdint>
#include <istream>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "frontend/cloud_sink.hpp"

namespace omnitraj {

// The points of the PCD data in `in` (a file of `file_bytes` bytes, read from its start),
// in the file's order without the NaN ones; possibly none. InputError(path, where, problem)
// on malformed input: `where` is the header entry ("FIELDS", "POINTS", ...), "header",
// "point I" (counted from 0) or "binary_compressed data".
// Points go to `sink` (a cloud past kMaxCloudPoints is refused, or reduced when it reduces).
std::vector<Vec3> read_pcd(const std::string& path, std::istream& in, std::uintmax_t file_bytes);
std::vector<Vec3> read_pcd(const std::string& path, std::istream& in, std::uintmax_t file_bytes,
                           CloudSink& sink);

}  // namespace omnitraj
