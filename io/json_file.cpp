#include "io/json_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string_view>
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

// The path of a value inside the document, one segment at a time: ".key" (cut to
// kMaxQuotedBytes) or "[i]". Built only when a message needs it, so that reading costs no
// more than the text (a path kept per value would make deep or long-keyed input quadratic).
void append_segment(std::string& path, bool in_object, std::string_view key,
                    std::size_t index) {
  if (in_object) {
    path += (path.empty() ? "" : ".") + capped(key);
  } else {
    path += "[" + std::to_string(index) + "]";
  }
}

// Refuses nesting deeper than `max_depth` before nlohmann sees the text: one pass over the
// characters outside strings, keeping only the open containers (at most max_depth of them),
// so a file of 200,000 '[' costs what its size costs. Malformed text is left to the parser.
void check_nesting(const std::string& text, const std::string& source, int max_depth) {
  struct Open {
    bool is_object;
    bool expect_key;      // objects: the next string is a key
    std::size_t key_at;   // objects: where the last key's text starts, and its length
    std::size_t key_length;
    std::size_t index;    // arrays: index of the current element
  };
  std::vector<Open> open;
  open.reserve(static_cast<std::size_t>(max_depth) + 1);
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n; ++i) {
    const char c = text[i];
    if (c == '"') {
      std::size_t j = i + 1;
      while (j < n && text[j] != '"') j += text[j] == '\\' ? 2 : 1;
      j = std::min(j, n);
      if (!open.empty() && open.back().is_object && open.back().expect_key) {
        open.back().key_at = i + 1;
        open.back().key_length = j - i - 1;
      }
      i = j;
    } else if (c == '[' || c == '{') {
      if (open.size() >= static_cast<std::size_t>(max_depth)) {
        // Name the field by its first levels: enough to find it, short whatever the depth.
        constexpr std::size_t kShownLevels = 8;
        std::string path;
        const std::size_t shown = std::min(open.size(), kShownLevels);
        for (std::size_t k = 0; k < shown; ++k)
          append_segment(path, open[k].is_object,
                         std::string_view(text).substr(open[k].key_at, open[k].key_length),
                         open[k].index);
        if (open.size() > shown) path += "...";
        std::size_t line = 0, column = 0;
        line_and_column(text, i, line, column);
        throw InputError(source, path,
                         "nests arrays and objects deeper than " + std::to_string(max_depth) +
                             " levels (the most a file may have; level " +
                             std::to_string(max_depth + 1) + " opens at line " +
                             std::to_string(line) + ", column " + std::to_string(column) + ")");
      }
      open.push_back(Open{c == '{', c == '{', 0, 0, 0});
    } else if (c == ']' || c == '}') {
      if (!open.empty()) open.pop_back();
    } else if (c == ',' && !open.empty()) {
      if (open.back().is_object)
        open.back().expect_key = true;
      else
        ++open.back().index;
    } else if (c == ':' && !open.empty() && open.back().is_object) {
      open.back().expect_key = false;
    }
  }
}

// Builds the document from nlohmann's SAX events, knowing at every moment where it is, so that
// errors can name the field (such as "corridor[2].A"): a key repeated in one object (a DOM
// parser would silently keep the last value), a number too large for a double, and a document
// of more values than limits.max_values. Syntax errors are reported by line and column.
class DocumentBuilder {
 public:
  DocumentBuilder(const std::string& text, const std::string& source, const JsonLimits& limits)
      : text_(text), source_(source), limits_(limits) {}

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
    if (dropping_ > 0) return true;
    Frame& top = frames_.back();
    // Every earlier key of this object is in it already (its value was placed before this key
    // came), so the object itself tells a repeated key; no second set of keys is kept.
    if (top.value->contains(k)) {
      std::string path = path_of(frames_.size());
      append_segment(path, true, k, 0);
      throw InputError(source_, path, "appears more than once in its object");
    }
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
      throw InputError(source_, dropping_ > 0 ? "" : next_path(),
                       "must be finite (" + capped(last_token) + " at " + where +
                           " is out of the range of a double)");
    }
    // nlohmann quotes the whole offending token (an unterminated string may be the file).
    throw InputError(source_, "", where + ": " + capped(reason(e), 2 * kMaxQuotedBytes));
  }

 private:
  struct Frame {
    json* value;
    bool is_object;
    bool drop_elements;                    // arrays: elements are kept as null
    std::string key;                       // objects: the key whose value comes next
    std::size_t next_index = 0;            // arrays: index of the next element
  };

  // nlohmann's message without its "[json.exception...] parse error at ...: " prefix.
  static std::string reason(const json::exception& e) {
    const std::string what = e.what();
    const std::size_t p = what.find("parse error");
    const std::size_t colon = p == std::string::npos ? p : what.find(": ", p);
    return colon == std::string::npos ? what : what.substr(colon + 2);
  }
  // Path of the container frames_[count - 1] ("" for the root).
  std::string path_of(std::size_t count) const {
    std::string path;
    for (std::size_t k = 1; k < count; ++k) {
      const Frame& parent = frames_[k - 1];
      append_segment(path, parent.is_object, parent.key, parent.next_index - 1);
    }
    return path;
  }
  // Path of the value that comes next.
  std::string next_path() const {
    if (frames_.empty()) return "";
    std::string path = path_of(frames_.size());
    const Frame& top = frames_.back();
    append_segment(path, top.is_object, top.key, top.next_index);
    return path;
  }

  // Places v in the innermost container and returns where it now lives. Pointers to the
  // open containers stay valid: only the innermost one is ever modified.
  json* place(json&& v) {
    if (++values_ > limits_.max_values)
      throw InputError(source_, next_path(),
                       "the file holds more than " + std::to_string(limits_.max_values) +
                           " values (the most a file may hold)");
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
  // Inside a dropped element (dropping_ > 0) events only keep count of the nesting.
  bool add(json&& v) {
    if (dropping_ > 0) return true;
    if (!frames_.empty() && frames_.back().drop_elements) v = json(nullptr);
    place(std::move(v));
    return true;
  }
  bool open(json&& container, bool is_object) {
    if (dropping_ > 0) {
      ++dropping_;
      return true;
    }
    if (!frames_.empty() && frames_.back().drop_elements) {
      place(json(nullptr));
      dropping_ = 1;
      return true;
    }
    const bool drop = !is_object && frames_.size() == 1 && frames_[0].is_object &&
                      !limits_.drop_elements_of.empty() &&
                      frames_[0].key == limits_.drop_elements_of;
    json* where = place(std::move(container));
    frames_.push_back(Frame{where, is_object, drop, {}, 0});
    return true;
  }
  bool close() {
    if (dropping_ > 0) {
      --dropping_;
      return true;
    }
    frames_.pop_back();
    return true;
  }

  const std::string& text_;
  const std::string& source_;
  const JsonLimits& limits_;
  json root_;
  std::vector<Frame> frames_;
  std::size_t values_ = 0;
  int dropping_ = 0;  // depth inside a dropped element
};

std::string size_text(std::size_t bytes) {
  return bytes % kMiB == 0 ? std::to_string(bytes / kMiB) + " MiB"
                           : std::to_string(bytes) + " bytes";
}

[[noreturn]] void too_large(const std::string& source, std::size_t bytes, std::size_t max) {
  throw InputError(source, "",
                   "is " + std::to_string(bytes) + " bytes, more than the " + size_text(max) +
                       " a file of this kind may have");
}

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
    if (n == 0) {  // no progress and no error: would loop forever
      errno = EIO;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

// Writes `text` into the existing non-regular file `target` (which `path` names).
void write_in_place(const std::string& path, const std::string& target, const std::string& text) {
  const int fd = ::open(target.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) write_error(path, error_text(errno));
  if (!write_all(fd, text)) {
    const int err = errno;
    ::close(fd);
    write_error(path, error_text(err));
  }
  // Pipes and most devices cannot be synced (EINVAL); that is no failure of the write.
  if (::fsync(fd) != 0 && errno != EINVAL && errno != ENOTSUP && errno != EROFS) {
    const int err = errno;
    ::close(fd);
    write_error(path, "fsync: " + error_text(err));
  }
  if (::close(fd) != 0) write_error(path, "close: " + error_text(errno));
}

}  // namespace

json parse_json_text(const std::string& text, const std::string& source_name,
                     const JsonLimits& limits) {
  if (text.size() > limits.max_bytes) too_large(source_name, text.size(), limits.max_bytes);
  check_nesting(text, source_name, limits.max_depth);
  DocumentBuilder builder(text, source_name, limits);
  // Strict (the whole text is one value), no comments: it is JSON, not JSON5.
  if (!json::sax_parse(text, &builder, json::input_format_t::json, /*strict=*/true,
                       /*ignore_comments=*/false))
    throw InputError(source_name, "", "cannot parse");  // unreachable: errors throw above
  return std::move(builder.document());
}

std::string lowercase_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string read_file_bytes(const std::string& path, std::size_t max_bytes) {
  if (path.empty()) throw InputError(path, "", "cannot read: no file name given");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) throw InputError(path, "", "cannot read: " + error_text(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st;
  if (::fstat(fd, &st) != 0) throw InputError(path, "", "cannot read: " + error_text(errno));
  if (S_ISDIR(st.st_mode)) throw InputError(path, "", "cannot read: is a directory");
  // A regular file too large is refused unread; a pipe or device is read up to the limit.
  if (S_ISREG(st.st_mode) && static_cast<std::uint64_t>(st.st_size) > max_bytes)
    too_large(path, static_cast<std::size_t>(st.st_size), max_bytes);
  std::string text;
  if (S_ISREG(st.st_mode)) text.reserve(static_cast<std::size_t>(st.st_size));
  char buffer[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path, "", "cannot read: " + error_text(errno));
    }
    if (text.size() + static_cast<std::size_t>(n) > max_bytes)
      too_large(path, text.size() + static_cast<std::size_t>(n), max_bytes);
    text.append(buffer, static_cast<std::size_t>(n));
  }
  return text;
}

json read_json_file(const std::string& path, const JsonLimits& limits) {
  return parse_json_text(read_file_bytes(path, limits.max_bytes), path, limits);
}

void write_file_atomically(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  if (path.empty()) write_error(path, "no file name given");
  // A symbolic link (such as /dev/stdout redirected to a file) names the file to replace; a
  // rename over the link itself would turn it into a regular file.
  fs::path target(path);
  struct stat st;
  if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    std::error_code ec;
    const fs::path resolved = fs::canonical(target, ec);
    if (!ec) target = resolved;  // a dangling link is replaced like a missing file
  }
  if (::stat(target.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) {
    // A device or pipe: renaming over it would replace the device node itself (as root,
    // /dev/full would become a regular file), so the text goes into it, every call checked.
    write_in_place(path, target.string(), text);
    return;
  }
  const std::string base = target.filename().string();
  if (base.empty() || base == "." || base == "..") write_error(path, "names a directory");
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";

  if (::stat(dir.c_str(), &st) != 0) {
    if (errno == ENOENT) write_error(path, "directory '" + dir.string() + "' does not exist");
    write_error(path, "directory '" + dir.string() + "': " + error_text(errno));
  }
  if (!S_ISDIR(st.st_mode)) write_error(path, "'" + dir.string() + "' is not a directory");

  bool keep_mode = false;
  mode_t mode = 0;
  if (::stat(target.c_str(), &st) == 0) {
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
  if (::rename(tmp.c_str(), target.c_str()) != 0) abandon("rename: ");

  // Make the rename itself durable; a failure here cannot undo the (complete) write.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace omnitraj
