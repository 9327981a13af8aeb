// Reading and writing the JSON files omnitraj exchanges with its users. Every failure is an
// InputError that names the file (and, for a syntax error, the line and column), so the
// command line can print one clear line and exit 2.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "io/input_limits.hpp"

namespace omnitraj {

// What one document may cost (io/input_limits.hpp); past any of them the input is refused in
// time and memory proportional to its size.
struct JsonLimits {
  std::size_t max_bytes = kMaxJsonFileBytes;
  int max_depth = kMaxJsonDepth;         // nested arrays and objects
  std::size_t max_values = kMaxJsonValues;  // values kept in memory
  // A top-level key whose array elements are parsed (so checked) but kept as null: the
  // trajectory file's samples, which no reader needs and which dominate its size.
  std::string drop_elements_of;
};

// Parses `text`; `source_name` is the file name used in messages. Rejects
//  - text longer than limits.max_bytes: InputError(source_name, "", "is N bytes, more than ...");
//  - nesting deeper than limits.max_depth, found by a linear scan before parsing:
//    InputError(source_name, "<path of the value, cut after a few levels>", "nests deeper ...");
//  - more than limits.max_values values: InputError(source_name, "<path>", "... values ...");
//  - syntax errors: InputError(source_name, "", "line L, column C: syntax error ..."), where
//    L, C (1-based) locate the last character read, i.e. the end of the offending token;
//  - a key repeated within one object (a DOM parser would silently keep the last one):
//    InputError(source_name, "<path of the key>", "appears more than once in its object");
//  - a number beyond the range of a double (1e999): InputError(source_name, "<its path>",
//    "must be finite (1e999 at line L, column C is out of the range of a double)").
// Keys and tokens quoted in messages are cut to kMaxQuotedBytes.
nlohmann::json parse_json_text(const std::string& text, const std::string& source_name,
                               const JsonLimits& limits = {});

// Reads and parses the file at `path` (which names it in messages). A missing, unreadable or
// non-regular file is InputError(path, "", "cannot read: ..."); a file over limits.max_bytes
// is refused before it is read.
nlohmann::json read_json_file(const std::string& path, const JsonLimits& limits = {});

// The whole file, at most `max_bytes`: a regular file larger than that is refused unread, a
// pipe or device read up to it; InputError(path, "", ...) on any failure.
std::string read_file_bytes(const std::string& path, std::size_t max_bytes);

// The extension of `path` with its dot, in lower case ("" when none): readers choose by it.
std::string lowercase_extension(const std::string& path);

// Replaces the file at `path` with `text` so that it is never seen half-written: the text goes
// to a temporary file in the same directory, is flushed to disk (fsync) and renamed over the
// target. On any failure (a full disk, a directory that went away, a write, fsync, close or
// rename that fails) the temporary file is removed, an existing target keeps its old content,
// and InputError(path, "", "cannot write: ...") says why. An existing target keeps its
// permission bits; a new file gets 0666 & ~umask. A symbolic link is followed (the file it
// names is replaced, the link kept). A target that exists but is no regular file (/dev/null,
// /dev/full, a pipe) cannot be replaced: the text is written into it, every write checked.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace omnitraj
