#include "study/results_db.hpp"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>

#include <fmt/format.h>

#include "core/error.hpp"

namespace omnitraj::study {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kSchemaSql = R"(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE problems(
  name TEXT PRIMARY KEY, family TEXT NOT NULL, seed INTEGER NOT NULL, description TEXT NOT NULL,
  ok INTEGER NOT NULL, error TEXT NOT NULL, hash TEXT NOT NULL, document TEXT NOT NULL);
CREATE TABLE variants(
  name TEXT PRIMARY KEY, solver TEXT NOT NULL, attitude_map TEXT NOT NULL, settings TEXT NOT NULL);
CREATE TABLE runs(
  key TEXT PRIMARY KEY, run_index INTEGER NOT NULL UNIQUE,
  problem TEXT NOT NULL REFERENCES problems(name), variant TEXT NOT NULL REFERENCES variants(name),
  repeat INTEGER NOT NULL, outcome TEXT NOT NULL, status TEXT, message TEXT, error TEXT,
  verified INTEGER NOT NULL, planner_check INTEGER, check_failures TEXT, collision_free INTEGER,
  min_clearance_m REAL, solver TEXT, attitude_map TEXT, form TEXT, constraints INTEGER,
  iterations INTEGER, evaluations INTEGER, pieces INTEGER, duration REAL, cost REAL,
  cost_parts TEXT, max_violation TEXT, violation_units TEXT, solve_time_ms REAL,
  wall_ms REAL NOT NULL, shard TEXT NOT NULL, host TEXT NOT NULL, finished_at TEXT NOT NULL,
  certified INTEGER, not_certified TEXT, certified_clearance_m REAL);
CREATE TABLE traces(
  run TEXT NOT NULL REFERENCES runs(key), point INTEGER NOT NULL, time_ms REAL NOT NULL,
  cost REAL, PRIMARY KEY(run, point)) WITHOUT ROWID;
)";

// The result's fields kept in columns of their own (the rest of `runs` is the run's identity
// and where it ran).
enum class Type { text, real, integer, boolean, json_text };
struct Column {
  const char* name;
  Type type;
};
const std::vector<Column>& result_columns() {
  static const std::vector<Column> c = {
      {"status", Type::text},           {"message", Type::text},
      {"error", Type::text},            {"verified", Type::boolean},
      {"planner_check", Type::boolean}, {"check_failures", Type::json_text},
      {"collision_free", Type::boolean}, {"min_clearance_m", Type::real},
      {"solver", Type::text},           {"attitude_map", Type::text},
      {"form", Type::text},             {"constraints", Type::integer},
      {"iterations", Type::integer},    {"evaluations", Type::integer},
      {"pieces", Type::integer},        {"duration", Type::real},
      {"cost", Type::real},             {"cost_parts", Type::json_text},
      {"max_violation", Type::json_text}, {"violation_units", Type::json_text},
      {"solve_time_ms", Type::real}};
  return c;
}
// Schema 2's columns, at the end of `runs` (ALTER TABLE adds them there on a schema-1 file).
const std::vector<Column>& certificate_columns() {
  static const std::vector<Column> c = {{"certified", Type::boolean},
                                        {"not_certified", Type::text},
                                        {"certified_clearance_m", Type::real}};
  return c;
}
// The result columns of a database of schema 2 (or 1).
std::vector<Column> columns_of(bool v1) {
  std::vector<Column> c = result_columns();
  if (!v1) c.insert(c.end(), certificate_columns().begin(), certificate_columns().end());
  return c;
}

void bind_value(Statement& st, int i, const json& v, Type type) {
  if (v.is_null()) {
    st.bind_null(i);
    return;
  }
  switch (type) {
    case Type::text: st.bind(i, v.is_string() ? v.get<std::string>() : v.dump()); break;
    case Type::real: st.bind(i, v.is_number() ? v.get<double>() : std::nan("")); break;
    case Type::integer: st.bind(i, v.is_number() ? v.get<std::int64_t>() : std::int64_t{0}); break;
    case Type::boolean: st.bind(i, v.is_boolean() ? v.get<bool>() : false); break;
    case Type::json_text: st.bind(i, v.dump()); break;
  }
}

json read_value(const Statement& st, int col, Type type) {
  if (st.is_null(col)) return nullptr;
  switch (type) {
    case Type::text: return st.text(col);
    case Type::real: return st.real(col);
    case Type::integer: return st.integer(col);
    case Type::boolean: return st.integer(col) != 0;
    case Type::json_text: return json::parse(st.text(col), nullptr, false);
  }
  return nullptr;
}

// What SQLite said, as one line for the user about the file.
[[noreturn]] void refuse(const std::string& path, const std::string& field, const std::string& why) {
  throw InputError(path, field, why);
}

std::string meta_value(Database& db, const std::string& key) {
  Statement st = db.prepare("SELECT value FROM meta WHERE key = ?");
  st.bind(1, key);
  return st.step() ? st.text(0) : std::string();
}

void write_meta(Database& db, const StudyInfo& info) {
  Statement st = db.prepare("INSERT INTO meta(key, value) VALUES(?, ?)");
  const std::vector<std::pair<std::string, std::string>> rows = {
      {"schema", kResultsSchema},          {"study_name", info.name},
      {"study_hash", info.hash},           {"study", info.identity.dump()},
      {"study_file", info.file},           {"target_gap", fmt::format("{:.17g}", info.target_gap)}};
  for (const auto& [k, v] : rows) {
    st.bind(1, k).bind(2, v);
    st.run();
  }
}

bool is_sqlite_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[16] = {};
  in.read(head, 16);
  return in.gcount() == 16 && std::memcmp(head, "SQLite format 3", 16) == 0;
}

}  // namespace

void check_database_path(const std::string& path) {
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) refuse(path, "", "cannot write: the folder " + dir.string() + " does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    refuse(path, "", "cannot write: the folder " + dir.string() + " is not writable (" + std::strerror(errno) + ")");
  if (fs::exists(p, ec) && ::access(path.c_str(), W_OK) != 0)
    refuse(path, "", std::string("cannot write: ") + std::strerror(errno));
}

namespace {

std::string columns_list(bool v1) {
  std::string s = "key, run_index, problem, variant, repeat, outcome, wall_ms, shard, host, finished_at";
  for (const Column& c : columns_of(v1)) s += std::string(", ") + c.name;
  return s;
}

// Schema 1 -> 2 in place: the two columns (NULL for the runs before them) and the new name.
void upgrade_v1(Database& db) {
  Transaction t(db);
  for (const Column& c : certificate_columns())
    db.exec(fmt::format("ALTER TABLE runs ADD COLUMN {} {}", c.name,
                        c.type == Type::text   ? "TEXT"
                        : c.type == Type::real ? "REAL"
                                               : "INTEGER"));
  Statement st = db.prepare("UPDATE meta SET value = ? WHERE key = 'schema'");
  st.bind(1, std::string(kResultsSchema));
  st.run();
  t.commit();
}

}  // namespace

const std::vector<std::string>& deterministic_fields() {
  static const std::vector<std::string> f = {
      "outcome",  "status",     "verified",  "planner_check", "check_failures",
      "collision_free", "solver", "attitude_map", "form", "constraints",
      "iterations", "evaluations", "pieces", "duration", "cost", "cost_parts", "max_violation"};
  return f;
}

std::string host_name() {
  char buffer[256] = {};
  if (::gethostname(buffer, sizeof buffer - 1) != 0) return "unknown";
  return buffer;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

StudyInfo ResultsDb::read_info(Database& db, const std::string& path, bool* v1) {
  std::string schema;
  try {
    schema = meta_value(db, "schema");
  } catch (const SqliteError& e) {
    refuse(path, "", std::string("is not an omnitraj results database (") + e.what() + ")");
  }
  if (schema.empty()) refuse(path, "meta.schema", "is not an omnitraj results database (no schema)");
  *v1 = schema == kResultsSchemaV1;
  if (schema != kResultsSchema && !*v1)
    refuse(path, "meta.schema",
           fmt::format("was written with schema {} (this omnitraj reads {}: a newer version "
                       "wrote it, or another program)", schema, kResultsSchema));
  StudyInfo info;
  info.name = meta_value(db, "study_name");
  info.hash = meta_value(db, "study_hash");
  info.file = meta_value(db, "study_file");
  info.identity = json::parse(meta_value(db, "study"), nullptr, false);
  const std::string gap = meta_value(db, "target_gap");
  if (!gap.empty()) info.target_gap = std::stod(gap);
  return info;
}

ResultsDb ResultsDb::create(const std::string& path, const StudyInfo& info) {
  std::error_code ec;
  if (fs::exists(path, ec)) refuse(path, "", "exists already (merge writes a new database)");
  check_database_path(path);
  try {
    Database db(path, Database::Mode::create);
    Transaction t(db);
    db.exec(kSchemaSql);
    write_meta(db, info);
    t.commit();
    return ResultsDb(std::move(db), info);
  } catch (const SqliteError& e) {
    refuse(path, "", std::string("cannot write: ") + e.what());
  }
}

ResultsDb ResultsDb::open_existing(const std::string& path, bool write) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) refuse(path, "", "cannot read: no such database");
  if (!is_sqlite_file(path)) refuse(path, "", "is not an SQLite database (an omnitraj study's results are)");
  if (write) check_database_path(path);
  try {
    Database db(path, write ? Database::Mode::read_write : Database::Mode::read_only);
    bool v1 = false;
    StudyInfo info = read_info(db, path, &v1);
    if (v1 && write) upgrade_v1(db), v1 = false;
    return ResultsDb(std::move(db), std::move(info), v1);
  } catch (const SqliteError& e) {
    refuse(path, "", std::string("cannot open: ") + e.what());
  }
}

ResultsDb ResultsDb::open_for_study(const std::string& path, const StudySpec& study) {
  StudyInfo info{study.name, study.hash, study.identity, study.target_gap, study.file};
  std::error_code ec;
  if (!fs::exists(path, ec)) return create(path, info);
  ResultsDb db = open_existing(path, true);
  if (db.info_.hash != study.hash)
    refuse(path, "meta.study_hash",
           fmt::format("holds the results of {} study '{}' (hash {}), not of this one ('{}', hash "
                       "{}): a study file that changed needs a new --db",
                       db.info_.name == study.name ? "an earlier version of the" : "the",
                       db.info_.name, db.info_.hash, study.name, study.hash));
  return db;
}

std::set<std::string> ResultsDb::finished_keys() {
  std::set<std::string> keys;
  Statement st = db_.prepare("SELECT key FROM runs");
  while (st.step()) keys.insert(st.text(0));
  return keys;
}

int ResultsDb::run_count() {
  Statement st = db_.prepare("SELECT COUNT(*) FROM runs");
  st.step();
  return static_cast<int>(st.integer(0));
}

void ResultsDb::put_problem(const StudyProblem& source, const BuiltProblem& built) {
  Statement find = db_.prepare("SELECT hash FROM problems WHERE name = ?");
  find.bind(1, source.name);
  if (find.step()) {
    if (find.text(0) != built.hash)
      refuse(path(), "problems." + source.name,
             "was built differently here (another omnitraj version, or a file that changed)");
    return;
  }
  Statement st = db_.prepare(
      "INSERT INTO problems(name, family, seed, description, ok, error, hash, document) "
      "VALUES(?, ?, ?, ?, ?, ?, ?, ?)");
  st.bind(1, source.name).bind(2, source.family).bind(3, static_cast<std::int64_t>(source.seed));
  st.bind(4, built.description).bind(5, built.ok).bind(6, built.error).bind(7, built.hash);
  st.bind(8, built.ok ? built.document.dump() : std::string("null"));
  st.run();
}

void ResultsDb::put_variants(const std::vector<StudyVariant>& variants) {
  Transaction t(db_);
  Statement st = db_.prepare(
      "INSERT OR IGNORE INTO variants(name, solver, attitude_map, settings) VALUES(?, ?, ?, ?)");
  for (const StudyVariant& v : variants) {
    st.bind(1, v.name).bind(2, v.solver).bind(3, v.attitude_map).bind(4, v.to_json()["settings"].dump());
    st.run();
  }
  t.commit();
}

void ResultsDb::record(const RunRecord& run) {
  Transaction t(db_);
  std::string placeholders = "?";
  const std::vector<Column> columns = columns_of(v1_);
  const std::size_t n = 10 + columns.size();
  for (std::size_t i = 1; i < n; ++i) placeholders += ", ?";
  Statement st = db_.prepare("INSERT INTO runs(" + columns_list(v1_) + ") VALUES(" + placeholders + ")");
  st.bind(1, run.key).bind(2, run.index).bind(3, run.problem).bind(4, run.variant);
  st.bind(5, run.repeat).bind(6, run.outcome).bind(7, run.wall_ms).bind(8, run.shard);
  st.bind(9, run.host).bind(10, run.finished_at);
  int i = 11;
  for (const Column& c : columns) {
    const json v = run.result.contains(c.name) ? run.result[c.name] : json(nullptr);
    if (std::string(c.name) == "verified") st.bind(i++, run.outcome == "verified");
    else bind_value(st, i++, v, c.type);
  }
  st.run();
  Statement tr = db_.prepare("INSERT INTO traces(run, point, time_ms, cost) VALUES(?, ?, ?, ?)");
  for (std::size_t k = 0; k < run.trace.size(); ++k) {
    tr.bind(1, run.key).bind(2, static_cast<std::int64_t>(k)).bind(3, run.trace[k].first).bind(4, run.trace[k].second);
    tr.run();
  }
  t.commit();
}

std::vector<RunRecord> ResultsDb::runs(bool with_traces) {
  std::vector<RunRecord> out;
  Statement st = db_.prepare("SELECT " + columns_list(v1_) + " FROM runs ORDER BY run_index");
  while (st.step()) {
    RunRecord r;
    r.key = st.text(0);
    r.index = static_cast<int>(st.integer(1));
    r.problem = st.text(2);
    r.variant = st.text(3);
    r.repeat = static_cast<int>(st.integer(4));
    r.outcome = st.text(5);
    r.wall_ms = st.real(6);
    r.shard = st.text(7);
    r.host = st.text(8);
    r.finished_at = st.text(9);
    int col = 10;
    for (const Column& c : columns_of(v1_)) {
      json v = read_value(st, col++, c.type);
      if (!v.is_null()) r.result[c.name] = std::move(v);
    }
    out.push_back(std::move(r));
  }
  if (with_traces) {
    std::map<std::string, std::size_t> at;
    for (std::size_t k = 0; k < out.size(); ++k) at[out[k].key] = k;
    Statement tr = db_.prepare("SELECT run, time_ms, cost FROM traces ORDER BY run, point");
    while (tr.step()) {
      const auto it = at.find(tr.text(0));
      if (it != at.end()) out[it->second].trace.emplace_back(tr.real(1), tr.real(2));
    }
  }
  return out;
}

std::map<std::string, std::string> ResultsDb::variant_settings() {
  std::map<std::string, std::string> out;
  Statement st = db_.prepare("SELECT name, settings FROM variants");
  while (st.step()) out[st.text(0)] = st.text(1);
  return out;
}

std::vector<std::pair<std::string, std::string>> ResultsDb::problems() {
  std::vector<std::pair<std::string, std::string>> out;
  Statement st = db_.prepare("SELECT name, family FROM problems ORDER BY name");
  while (st.step()) out.emplace_back(st.text(0), st.text(1));
  return out;
}

std::pair<int, int> ResultsDb::merge_from(const std::string& part) {
  bool part_v1 = false;
  {
    ResultsDb other = open_existing(part, false);
    part_v1 = other.v1_;
    if (other.info_.hash != info_.hash)
      refuse(part, "meta.study_hash",
             fmt::format("holds study '{}' (hash {}), not '{}' (hash {}) like {}: only shards of "
                         "one study merge", other.info_.name, other.info_.hash, info_.name,
                         info_.hash, path()));
  }
  try {
    Statement attach = db_.prepare("ATTACH DATABASE ? AS part");
    attach.bind(1, part);
    attach.run();
  } catch (const SqliteError& e) {
    refuse(part, "", std::string("cannot attach: ") + e.what());
  }
  struct Detach {
    Database& db;
    ~Detach() {
      try {
        db.exec("DETACH DATABASE part");
      } catch (...) {
      }
    }
  } detach{db_};
  Transaction t(db_);
  // Problems and variants: the same name must mean the same thing.
  {
    Statement st = db_.prepare(
        "SELECT p.name FROM part.problems p JOIN main.problems m ON m.name = p.name "
        "WHERE p.hash IS NOT m.hash LIMIT 1");
    if (st.step())
      refuse(part, "problems." + st.text(0), "differs from the problem of that name in " + path());
  }
  db_.exec("INSERT INTO main.problems SELECT * FROM part.problems "
           "WHERE name NOT IN (SELECT name FROM main.problems)");
  {
    Statement st = db_.prepare(
        "SELECT p.name FROM part.variants p JOIN main.variants m ON m.name = p.name "
        "WHERE p.solver IS NOT m.solver OR p.attitude_map IS NOT m.attitude_map OR "
        "p.settings IS NOT m.settings LIMIT 1");
    if (st.step())
      refuse(part, "variants." + st.text(0), "differs from the variant of that name in " + path());
  }
  db_.exec("INSERT INTO main.variants SELECT * FROM part.variants "
           "WHERE name NOT IN (SELECT name FROM main.variants)");
  // A run in both: its deterministic fields must agree (then it is kept once).
  std::string differ;
  for (const std::string& f : deterministic_fields())
    differ += (differ.empty() ? "" : " OR ") + fmt::format("p.{0} IS NOT m.{0}", f);
  {
    Statement st = db_.prepare("SELECT p.key, p.run_index IS NOT m.run_index FROM part.runs p JOIN "
                               "main.runs m ON m.key = p.key WHERE p.run_index IS NOT m.run_index OR " +
                               differ + " LIMIT 1");
    if (st.step()) {
      const std::string key = st.text(0);
      std::string field = "run_index";
      if (!st.integer(1))
        for (const std::string& f : deterministic_fields()) {
          Statement one = db_.prepare(fmt::format(
              "SELECT 1 FROM part.runs p JOIN main.runs m ON m.key = p.key WHERE p.key = ? AND "
              "p.{0} IS NOT m.{0}", f));
          one.bind(1, key);
          if (one.step()) {
            field = f;
            break;
          }
        }
      refuse(part, "runs." + field,
             fmt::format("run '{}' is in {} too with a different {}: the two were not made by "
                         "the same program on the same study", key, path(), field));
    }
  }
  db_.exec("DROP TABLE IF EXISTS temp.new_runs");
  db_.exec("CREATE TEMP TABLE new_runs AS SELECT key FROM part.runs "
           "WHERE key NOT IN (SELECT key FROM main.runs)");
  int added = 0, total = 0;
  {
    Statement count = db_.prepare("SELECT (SELECT COUNT(*) FROM temp.new_runs), (SELECT COUNT(*) FROM part.runs)");
    count.step();
    added = static_cast<int>(count.integer(0));
    total = static_cast<int>(count.integer(1));
  }
  // By name: a schema-1 part has no certificate columns (NULL here).
  const std::string cols = columns_list(part_v1);
  db_.exec("INSERT INTO main.runs(" + cols + ") SELECT " + cols +
           " FROM part.runs WHERE key IN (SELECT key FROM temp.new_runs)");
  db_.exec("INSERT INTO main.traces SELECT * FROM part.traces WHERE run IN (SELECT key FROM temp.new_runs)");
  db_.exec("DROP TABLE temp.new_runs");
  t.commit();
  return {added, total - added};
}

}  // namespace omnitraj::study
