#include "io/json_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_set>
#include <vector>

#include "core/error.hpp"

namespace omnitraj {
namespace {

using nlohmann::json;

// strerror with a lower-case first letter, to read well inside a sentence.
std::string error_text(int err) {
  std::string s = std::strerror(err);
  if (!s.empty() && s.size() > 1 && std::islower(static_cast<unsigned char>(s[1])))
    s[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(s[0])));
  return s;
}

// 1-based line and column (in bytes) of the 0-based byte offset `at` in text.
void line_and_column(const std::string& text, std::size_t at, std::size_t& line,
                     std::size_t& column) {
  at = std::min(at, text.size());
  line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  column = at - line_start + 1;
}

// Builds the document from nlohmann's SAX events, knowing at every moment where it is (as a
// field path such as "corridor[2].A"), so that errors can name the field: a key repeated in
// one object (a DOM parser would silently keep the last value) and a number too large for a
// double. Syntax errors are reported by line and column.
class DocumentBuilder {
 public:
  DocumentBuilder(const std::string& text, const std::string& source)
      : text_(text), source_(source) {}

  json& document() { return root_; }

  bool null() { return add(json(nullptr)); }
  bool boolean(bool v) { return add(json(v)); }
  bool number_integer(json::number_integer_t v) { return add(json(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return add(json(v)); }
  bool number_float(json::number_float_t v, const json::string_t&) { return add(json(v)); }
  bool string(json::string_t& v) { return add(json(std::move(v))); }
  bool binary(json::binary_t& v) { return add(json::binary(std::move(v))); }

  bool start_object(std::size_t) { return open(json::object(), true); }
  bool start_array(std::size_t) { return open(json::array(), false); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(json::string_t& k) {
    Frame& top = frames_.back();
    if (!top.keys.insert(k).second)
      throw InputError(source_, join(top.path, k), "appears more than once in its object");
    top.key = std::move(k);
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token,
                   const json::exception& e) {
    std::size_t line = 0, column = 0;
    // `position` counts the characters read, so the offending one is at position - 1 (the
    // end of the input when it is text.size() + 1).
    line_and_column(text_, position > 0 ? position - 1 : 0, line, column);
    const std::string where =
        "line " + std::to_string(line) + ", column " + std::to_string(column);
    if (e.id == 406) {  // number overflow: name the field, it is the user's number
      throw InputError(source_, next_path(),
                       "must be finite (" + last_token + " at " + where +
                           " is out of the range of a double)");
    }
    throw InputError(source_, "", where + ": " + reason(e));
  }

 private:
  struct Frame {
    json* value;
    bool is_object;
    std::string path;
    std::unordered_set<std::string> keys;  // objects: keys seen so far
    std::string key;                       // objects: the key whose value comes next
    std::size_t next_index = 0;            // arrays: index of the next element
  };

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  // nlohmann's message without its "[json.exception...] parse error at ...: " prefix.
  static std::string reason(const json::exception& e) {
    const std::string what = e.what();
    const std::size_t p = what.find("parse error");
    const std::size_t colon = p == std::string::npos ? p : what.find(": ", p);
    return colon == std::string::npos ? what : what.substr(colon + 2);
  }
  // Path of the value that comes next.
  std::string next_path() const {
    if (frames_.empty()) return "";
    const Frame& top = frames_.back();
    if (top.is_object) return join(top.path, top.key);
    return top.path + "[" + std::to_string(top.next_index) + "]";
  }

  // Places v in the innermost container and returns where it now lives. Pointers to the
  // open containers stay valid: only the innermost one is ever modified.
  json* place(json&& v) {
    if (frames_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    Frame& top = frames_.back();
    if (top.is_object) return &((*top.value)[top.key] = std::move(v));
    ++top.next_index;
    top.value->push_back(std::move(v));
    return &top.value->back();
  }
  bool add(json&& v) {
    place(std::move(v));
    return true;
  }
  bool open(json&& container, bool is_object) {
    std::string path = next_path();
    json* where = place(std::move(container));
    frames_.push_back(Frame{where, is_object, std::move(path), {}, {}, 0});
    return true;
  }
  bool close() {
    frames_.pop_back();
    return true;
  }

  const std::string& text_;
  const std::string& source_;
  json root_;
  std::vector<Frame> frames_;
};

[[noreturn]] void write_error(const std::string& path, const std::string& why) {
  throw InputError(path, "", "cannot write: " + why);
}

// A name in `dir` no other writer uses (O_EXCL makes sure of it when the file is created).
std::string temporary_name(const std::filesystem::path& dir, const std::string& base) {
  static std::atomic<unsigned long> counter{0};
  const auto ticks = std::chrono::steady_clock::now().time_since_epoch().count();
  return (dir / ("." + base + ".tmp-" + std::to_string(::getpid()) + "-" +
                 std::to_string(counter++) + "-" + std::to_string(ticks % 1000000)))
      .string();
}

bool write_all(int fd, const std::string& text) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

json parse_json_text(const std::string& text, const std::string& source_name) {
  DocumentBuilder builder(text, source_name);
  // Strict (the whole text is one value), no comments: it is JSON, not JSON5.
  if (!json::sax_parse(text, &builder, json::input_format_t::json, /*strict=*/true,
                       /*ignore_comments=*/false))
    throw InputError(source_name, "", "cannot parse");  // unreachable: errors throw above
  return std::move(builder.document());
}

json read_json_file(const std::string& path) {
  if (path.empty()) throw InputError(path, "", "cannot read: no file name given");
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    throw InputError(path, "", "cannot read: " + error_text(errno));
  }
  if (S_ISDIR(st.st_mode)) throw InputError(path, "", "cannot read: is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot read: " + error_text(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, "", "cannot read: read error");
  return parse_json_text(text.str(), path);
}

void write_file_atomically(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  if (path.empty()) write_error(path, "no file name given");
  const fs::path target(path);
  const std::string base = target.filename().string();
  if (base.empty() || base == "." || base == "..") write_error(path, "names a directory");
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";

  struct stat st;
  if (::stat(dir.c_str(), &st) != 0) {
    if (errno == ENOENT) write_error(path, "directory '" + dir.string() + "' does not exist");
    write_error(path, "directory '" + dir.string() + "': " + error_text(errno));
  }
  if (!S_ISDIR(st.st_mode)) write_error(path, "'" + dir.string() + "' is not a directory");

  bool keep_mode = false;
  mode_t mode = 0;
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) write_error(path, "is a directory");
    keep_mode = true;
    mode = st.st_mode & 07777;
  }

  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    tmp = temporary_name(dir, base);
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) {
    write_error(path, "cannot create a temporary file in '" + dir.string() +
                          "': " + error_text(errno));
  }

  auto abandon = [&](const std::string& why) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    write_error(path, why + error_text(err));
  };
  if (keep_mode) (void)::fchmod(fd, mode);  // best effort: the content matters more
  if (!write_all(fd, text)) abandon("");
  if (::fsync(fd) != 0) abandon("fsync: ");
  const int closed = ::close(fd);
  fd = -1;
  if (closed != 0) abandon("close: ");
  if (::rename(tmp.c_str(), path.c_str()) != 0) abandon("rename: ");

  // Make the rename itself durable; a failure here cannot undo the (complete) write.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace omnitraj
