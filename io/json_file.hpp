// Reading and writing the JSON files omnitraj exchanges with its users. Every failure is an
// InputError that names the file (and, for a syntax error, the line and column), so the
// command line can print one clear line and exit 2.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace omnitraj {

// Parses `text`; `source_name` is the file name used in messages. Rejects
//  - syntax errors: InputError(source_name, "", "line L, column C: syntax error ..."), where
//    L, C (1-based) locate the last character read, i.e. the end of the offending token;
//  - a key repeated within one object (a DOM parser would silently keep the last one):
//    InputError(source_name, "<path of the key>", "appears more than once in its object");
//  - a number beyond the range of a double (1e999): InputError(source_name, "<its path>",
//    "must be finite (1e999 at line L, column C is out of the range of a double)").
nlohmann::json parse_json_text(const std::string& text, const std::string& source_name);

// Reads and parses the file at `path` (which names it in messages). A missing, unreadable or
// non-regular file is InputError(path, "", "cannot read: ...").
nlohmann::json read_json_file(const std::string& path);

// Replaces the file at `path` with `text` so that it is never seen half-written: the text goes
// to a temporary file in the same directory, is flushed to disk (fsync) and renamed over the
// target. On any failure the temporary file is removed, an existing target keeps its old
// content, and InputError(path, "", "cannot write: ...") says why (e.g. the directory does not
// exist). An existing target keeps its permission bits; a new file gets 0666 & ~umask.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace omnitraj
