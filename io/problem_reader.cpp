#include "io/problem_reader.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <filesystem>
#include <vector>

#include "attitude/attitude_map.hpp"
#include "plugins/builtins.hpp"
#include "core/error.hpp"
#include "plugins/plugin_loader.hpp"
#include "io/actuators_json.hpp"
#include "io/input_limits.hpp"
#include "io/json_file.hpp"
#include "io/mesh_reader.hpp"
#include "math/convex_hull.hpp"
#include "penalties/penalty.hpp"
#include "solvers/solver.hpp"

namespace omnitraj {
namespace {

using nlohmann::json;

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string at_index(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}
std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return json(v).dump();
}
std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// Typed access to JSON values; every failure names the file and the field.
class Reader {
 public:
  explicit Reader(const std::string& file) : file_(file) {}
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw InputError(file_, field, problem);
  }

  // A key's value, or nullptr when the object does not have it.
  static const json* find(const json& object, const std::string& key) {
    auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }
  const json& required(const json& object, const std::string& path,
                       const std::string& key) const {
    const json* v = find(object, key);
    if (!v) fail(join(path, key), "is required");
    return *v;
  }

  void expect_object(const json& v, const std::string& field) const {
    if (!v.is_object()) fail(field, "must be an object (got " + type_of(v) + ")");
  }
  void expect_array(const json& v, const std::string& field, const std::string& of) const {
    if (!v.is_array()) fail(field, "must be an array of " + of + " (got " + type_of(v) + ")");
  }

  // Typos must not pass silently: any key outside `known` is an error listing them.
  void only_known_keys(const json& object, const std::string& path,
                       std::vector<std::string> known) const {
    std::sort(known.begin(), known.end());
    for (const auto& item : object.items()) {
      if (std::binary_search(known.begin(), known.end(), item.key())) continue;
      std::string best;
      std::size_t best_distance = 3;  // suggest only close matches
      for (const auto& k : known) {
        // The distance is at least the difference in length: a huge key costs no O(n m) pass.
        const std::size_t a = item.key().size(), b = k.size();
        if ((a > b ? a - b : b - a) >= best_distance) continue;
        const std::size_t d = edit_distance(lower(item.key()), lower(k));
        if (d < best_distance) {
          best_distance = d;
          best = k;
        }
      }
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      fail(join(path, capped(item.key())),
           "unknown key" + (best.empty() ? std::string() : "; did you mean '" + best + "'?") +
               " (known: " + list + ")");
    }
  }

  double number(const json& v, const std::string& field) const {
    if (!v.is_number()) fail(field, "must be a number (got " + type_of(v) + ")");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(field, "must be finite (got " + number_text(d) + ")");
    return d;
  }
  double positive(const json& v, const std::string& field) const {
    const double d = number(v, field);
    if (!(d > 0.0)) fail(field, "must be > 0 (got " + v.dump() + ")");
    return d;
  }
  double non_negative(const json& v, const std::string& field) const {
    const double d = number(v, field);
    if (!(d >= 0.0)) fail(field, "must be >= 0 (got " + v.dump() + ")");
    return d;
  }
  // An integral number (4 or 4.0) in [lo, hi].
  int integer(const json& v, const std::string& field, int lo, int hi) const {
    const double d = number(v, field);
    if (d != std::floor(d)) fail(field, "must be an integer (got " + v.dump() + ")");
    if (d < lo || d > hi) {
      fail(field, hi == INT_MAX ? "must be >= " + std::to_string(lo) + " (got " + v.dump() + ")"
                                : "must be between " + std::to_string(lo) + " and " +
                                      std::to_string(hi) + " (got " + v.dump() + ")");
    }
    return static_cast<int>(d);
  }
  bool boolean(const json& v, const std::string& field) const {
    if (!v.is_boolean()) fail(field, "must be true or false (got " + type_of(v) + ")");
    return v.get<bool>();
  }
  std::string text(const json& v, const std::string& field, bool allow_empty = false) const {
    if (!v.is_string()) fail(field, "must be a string (got " + type_of(v) + ")");
    std::string s = v.get<std::string>();
    if (s.empty() && !allow_empty) fail(field, "must not be empty");
    return s;
  }
  // A name of a term, attitude map or solver: messages quote it, so its length is bounded.
  std::string name(const json& v, const std::string& field) const {
    std::string s = text(v, field);
    if (s.size() > kMaxNameLength)
      fail(field, "is " + std::to_string(s.size()) + " characters long, more than the " +
                      std::to_string(kMaxNameLength) + " a name may have ('" + capped(s) + "')");
    return s;
  }
  // Refuses an array of more than `limit` entries before any of them is read.
  void at_most(const json& v, const std::string& field, std::size_t limit,
               const std::string& what) const {
    if (v.is_array() && v.size() > limit)
      fail(field, "has " + std::to_string(v.size()) + " " + what + ", more than the " +
                      std::to_string(limit) + " allowed");
  }
  template <int N>
  Eigen::Matrix<double, N, 1> vector(const json& v, const std::string& field) const {
    const std::string what = "an array of " + std::to_string(N) + " numbers";
    expect_array(v, field, std::to_string(N) + " numbers");
    if (v.size() != N) fail(field, "must be " + what + " (got " + std::to_string(v.size()) + ")");
    Eigen::Matrix<double, N, 1> out;
    for (int i = 0; i < N; ++i) out[i] = number(v[i], at_index(field, i));
    return out;
  }

 static std::string type_of(const json& v) { return v.is_number() ? "number" : v.type_name(); }

 private:
  const std::string& file_;
};

// ---------------------------------------------------------------------------------------
// vehicle

Mat3 read_inertia(const Reader& r, const json& v, const std::string& f) {
  const std::string expected = "must be 3 principal moments [Jxx, Jyy, Jzz] or a 3x3 matrix";
  if (!v.is_array() || v.size() != 3) {
    const std::string got = v.is_array() ? std::to_string(v.size()) + " entries" : Reader::type_of(v);
    r.fail(f, expected + " (got " + got + ")");
  }
  const bool matrix = std::any_of(v.begin(), v.end(), [](const json& e) { return e.is_array(); });
  if (!matrix) {
    Vec3 moments;
    for (int i = 0; i < 3; ++i) moments[i] = r.positive(v[i], at_index(f, i));
    return moments.asDiagonal();
  }
  Mat3 J;
  for (int i = 0; i < 3; ++i) J.row(i) = r.vector<3>(v[i], at_index(f, i)).transpose();
  const double scale = J.cwiseAbs().maxCoeff();
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      if (std::abs(J(i, j) - J(j, i)) > 1e-9 * scale) {
        r.fail(f, "must be symmetric (element [" + std::to_string(i) + "][" + std::to_string(j) +
                      "] is " + number_text(J(i, j)) + " but [" + std::to_string(j) + "][" +
                      std::to_string(i) + "] is " + number_text(J(j, i)) + ")");
      }
    }
  }
  J = 0.5 * (J + J.transpose()).eval();
  // Eigenvalues rather than a bare Cholesky so that a nearly singular matrix is caught too.
  const Vec3 eig = Eigen::SelfAdjointEigenSolver<Mat3>(J, Eigen::EigenvaluesOnly).eigenvalues();
  if (!(eig[0] > 1e-12 * std::abs(eig[2])) || !(eig[2] > 0.0))
    r.fail(f, "is not positive definite (smallest eigenvalue " + number_text(eig[0]) + ")");
  return J;
}

std::vector<Vec3> read_shape(const Reader& r, const json& v, const std::string& f) {
  r.expect_array(v, f, "vertices [x, y, z]");
  r.at_most(v, f, kMaxShapeVertices, "vertices");
  std::vector<Vec3> shape;
  for (std::size_t i = 0; i < v.size(); ++i) shape.push_back(r.vector<3>(v[i], at_index(f, i)));
  if (shape.size() < 4)
    r.fail(f, "needs at least 4 vertices (got " + std::to_string(shape.size()) + ")");
  // The convex hull must be a solid: the centred vertices must span 3-D.
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : shape) mean += p;
  mean /= static_cast<double>(shape.size());
  Eigen::Matrix<double, Eigen::Dynamic, 3> centred(shape.size(), 3);
  for (std::size_t i = 0; i < shape.size(); ++i) centred.row(i) = (shape[i] - mean).transpose();
  const Vec3 sv = Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 3>>(centred)
                      .singularValues();
  if (!(sv[0] > 0.0)) r.fail(f, "degenerate shape: all vertices coincide");
  if (!(sv[1] > 1e-9 * sv[0])) r.fail(f, "degenerate shape: the vertices are collinear");
  if (!(sv[2] > 1e-9 * sv[0])) r.fail(f, "degenerate shape: the vertices are coplanar");
  return shape;
}

json vertices_json(const std::vector<Vec3>& vertices) {
  json a = json::array();
  for (const Vec3& v : vertices) a.push_back({v.x(), v.y(), v.z()});
  return a;
}

// "shape": "body.obj" or {"mesh": "body.obj", "scale": 0.001, "up_axis": "y"}: the mesh read
// through assimp (relative paths from the problem file's folder), its convex hull's vertices
// the shape.
std::vector<Vec3> read_shape_mesh(const Reader& r, const json& v, const std::string& f,
                                  const std::string& base_dir, Vehicle::ShapeMesh& mesh) {
  namespace fs = std::filesystem;
  std::string file;
  if (v.is_string()) {
    file = r.text(v, f);
  } else {
    // "hull": what the writer stores for readers without a mesh reader; the mesh decides.
    r.only_known_keys(v, f, {"mesh", "scale", "up_axis", "hull"});
    file = r.text(r.required(v, f, "mesh"), join(f, "mesh"));
    if (const json* s = Reader::find(v, "scale")) mesh.scale = r.positive(*s, join(f, "scale"));
    if (const json* u = Reader::find(v, "up_axis")) mesh.up_axis = r.text(*u, join(f, "up_axis"));
  }
  const fs::path p(file);
  mesh.file = p.is_relative() && !base_dir.empty() ? (fs::path(base_dir) / p).lexically_normal().string()
                                                   : p.string();
  std::vector<Vec3> shape;
  try {
    MeshReadOptions o;
    o.scale = mesh.scale;
    o.up_axis = mesh.up_axis;
    const TriangleMesh m = read_mesh_file(mesh.file, o);
    shape = convex_hull(m.vertices, mesh.file).vertices;
  } catch (const InputError& e) {
    r.fail(f, e.what());
  } catch (const std::invalid_argument& e) {
    r.fail(f, e.what());
  }
  if (shape.size() > kMaxShapeVertices)
    r.fail(f, "the mesh's convex hull has " + std::to_string(shape.size()) +
                  " vertices, more than the " + std::to_string(kMaxShapeVertices) +
                  " a shape may have (simplify the mesh)");
  return shape;
}

Vehicle read_vehicle(const Reader& r, const json& doc, const std::string& base_dir) {
  const std::string f = "vehicle";
  const json& v = r.required(doc, "", f);
  r.expect_object(v, f);
  r.only_known_keys(v, f, {"mass", "inertia", "shape", "actuators"});
  Vehicle vehicle;
  vehicle.mass = r.positive(r.required(v, f, "mass"), join(f, "mass"));
  if (const json* J = Reader::find(v, "inertia")) vehicle.inertia = read_inertia(r, *J, join(f, "inertia"));
  const json& shape = r.required(v, f, "shape");
  if (shape.is_string() || shape.is_object()) {
    Vehicle::ShapeMesh mesh;
    const std::vector<Vec3> hull = read_shape_mesh(r, shape, join(f, "shape"), base_dir, mesh);
    vehicle.shape = read_shape(r, vertices_json(hull), join(f, "shape"));
    vehicle.shape_mesh = mesh;
  } else {
    vehicle.shape = read_shape(r, shape, join(f, "shape"));
  }
  if (const json* a = Reader::find(v, "actuators"))
    vehicle.actuators = actuators_from_json(*a, r.file(), join(f, "actuators"));
  return vehicle;
}

// ---------------------------------------------------------------------------------------
// start, goal

BoundaryState read_boundary(const Reader& r, const json& doc, const std::string& f) {
  const json& v = r.required(doc, "", f);
  r.expect_object(v, f);
  r.only_known_keys(v, f, {"position", "attitude", "velocity", "acceleration", "jerk",
                           "angular_velocity"});
  BoundaryState s;
  s.position = r.vector<3>(r.required(v, f, "position"), join(f, "position"));
  if (const json* q = Reader::find(v, "attitude")) {
    const std::string fq = join(f, "attitude");
    const Vec4 raw = r.vector<4>(*q, fq);
    const double n = raw.stableNorm();
    if (!(n > 0.0)) r.fail(fq, "is a zero quaternion (it has no attitude to normalise)");
    s.attitude = raw / n;
  }
  const std::pair<const char*, Vec3 BoundaryState::*> vectors[] = {
      {"velocity", &BoundaryState::velocity},
      {"acceleration", &BoundaryState::acceleration},
      {"jerk", &BoundaryState::jerk},
      {"angular_velocity", &BoundaryState::angular_velocity}};
  for (const auto& [key, member] : vectors)
    if (const json* x = Reader::find(v, key)) s.*member = r.vector<3>(*x, join(f, key));
  return s;
}

// ---------------------------------------------------------------------------------------
// corridor

PolytopeSpec read_polytope(const Reader& r, const json& v, const std::string& f) {
  r.expect_object(v, f);
  r.only_known_keys(v, f, {"A", "b"});
  const std::string fA = join(f, "A"), fb = join(f, "b");
  const json& A = r.required(v, f, "A");
  r.expect_array(A, fA, "rows [nx, ny, nz]");
  if (A.empty()) r.fail(fA, "must have at least one row");
  r.at_most(A, fA, kMaxPlanesPerPolytope, "rows (planes)");
  PolytopeSpec p;
  p.A.resize(static_cast<Eigen::Index>(A.size()), 3);
  for (std::size_t k = 0; k < A.size(); ++k) {
    const Vec3 row = r.vector<3>(A[k], at_index(fA, k));
    if (row.isZero(0.0)) r.fail(at_index(fA, k), "is a zero normal (a row must not be [0, 0, 0])");
    p.A.row(static_cast<Eigen::Index>(k)) = row.transpose();
  }
  const json& b = r.required(v, f, "b");
  r.expect_array(b, fb, "numbers");
  if (b.size() != A.size()) {
    r.fail(fb, "has " + std::to_string(b.size()) + " entries but A has " +
                   std::to_string(A.size()) + " rows");
  }
  p.b.resize(static_cast<Eigen::Index>(b.size()));
  for (std::size_t k = 0; k < b.size(); ++k)
    p.b[static_cast<Eigen::Index>(k)] = r.number(b[k], at_index(fb, k));
  return p;
}

std::vector<PolytopeSpec> read_corridor(const Reader& r, const json& doc) {
  const std::string f = "corridor";
  const json& v = r.required(doc, "", f);
  r.expect_array(v, f, "polytopes {\"A\": [...], \"b\": [...]}");
  if (v.empty()) r.fail(f, "must contain at least one polytope");
  r.at_most(v, f, kMaxPolytopes, "polytopes");
  std::vector<PolytopeSpec> corridor;
  for (std::size_t i = 0; i < v.size(); ++i) corridor.push_back(read_polytope(r, v[i], at_index(f, i)));
  return corridor;
}

std::vector<CorridorJoint> read_corridor_joints(const Reader& r, const json& doc) {
  const json* v = Reader::find(doc, "corridor_joints");
  if (!v) return {};
  const std::string f = "corridor_joints";
  r.expect_array(*v, f, "joint poses {\"position\": [x, y, z], \"attitude\": [w, x, y, z]}");
  r.at_most(*v, f, kMaxPolytopes, "joints");
  std::vector<CorridorJoint> joints;
  for (std::size_t i = 0; i < v->size(); ++i) {
    const std::string fi = at_index(f, i);
    const json& j = (*v)[i];
    r.expect_object(j, fi);
    r.only_known_keys(j, fi, {"position", "attitude"});
    CorridorJoint c;
    c.position = r.vector<3>(r.required(j, fi, "position"), join(fi, "position"));
    const std::string fq = join(fi, "attitude");
    const Vec4 raw = r.vector<4>(r.required(j, fi, "attitude"), fq);
    const double n = raw.stableNorm();
    if (!(n > 0.0)) r.fail(fq, "is a zero quaternion (it has no attitude to normalise)");
    c.attitude = raw / n;
    joints.push_back(c);
  }
  return joints;
}

// ---------------------------------------------------------------------------------------
// penalties

std::vector<TermSpec> read_penalties(const Reader& r, const json& doc) {
  const std::vector<TermSpec> defaults = default_penalties();
  const json* v = Reader::find(doc, "penalties");
  if (!v) return defaults;
  const std::string f = "penalties";
  r.expect_array(*v, f, "terms {\"type\": ..., \"weight\": ...}");
  r.at_most(*v, f, kMaxTerms, "terms");
  // An empty list is a problem without terms (the dense check still holds the body inside
  // the corridor); leaving the key out gives the paper's four.
  std::vector<TermSpec> terms;
  for (std::size_t i = 0; i < v->size(); ++i) {
    const json& t = (*v)[i];
    const std::string fi = at_index(f, i);
    r.expect_object(t, fi);
    TermSpec term;
    term.type = r.name(r.required(t, fi, "type"), join(fi, "type"));
    auto builtin = std::find_if(defaults.begin(), defaults.end(),
                                [&](const TermSpec& d) { return d.type == term.type; });
    term.weight = builtin != defaults.end() ? builtin->weight : 1.0;
    if (const json* w = Reader::find(t, "weight")) term.weight = r.positive(*w, join(fi, "weight"));
    if (const json* e = Reader::find(t, "enabled")) term.enabled = r.boolean(*e, join(fi, "enabled"));
    // The built-in limits' "max" is checked here as well, since the reader knows those terms
    // (default_penalties()); any other parameter is the term's own to check.
    if (builtin != defaults.end() && builtin->params.contains("max"))
      if (const json* m = Reader::find(t, "max")) r.positive(*m, join(fi, "max"));
    if (const json* n = Reader::find(t, "name")) {
      term.name = r.text(*n, join(fi, "name"));
      const bool word = !term.name.empty() && term.name.size() <= 64 &&
                        std::all_of(term.name.begin(), term.name.end(), [](char c) {
                          return std::isalnum(static_cast<unsigned char>(c)) || c == '_' ||
                                 c == '-';
                        });
      if (!word) r.fail(join(fi, "name"), "must be 1 to 64 letters, digits, '_' or '-'");
    }
    // The term's own parameters: its name, type, weight and switch live in TermSpec only.
    term.params = t;
    for (const char* key : {"type", "weight", "enabled", "name"}) term.params.erase(key);
    term.field = fi;
    terms.push_back(std::move(term));
  }
  check_term_names(terms, r.file());
  return terms;
}

// ---------------------------------------------------------------------------------------
// plugins

std::vector<std::string> read_plugins(const Reader& r, const json& doc, const std::string& base_dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> plugins;
  const json* v = Reader::find(doc, "plugins");
  if (!v) return plugins;
  r.expect_array(*v, "plugins", "paths of shared libraries");
  for (std::size_t i = 0; i < v->size(); ++i) {
    const fs::path p(r.text((*v)[i], at_index("plugins", i)));
    plugins.push_back(p.is_relative() && !base_dir.empty()
                          ? (fs::path(base_dir) / p).lexically_normal().string()
                          : p.string());
  }
  return plugins;
}

// ---------------------------------------------------------------------------------------
// settings: one row per Settings member, so the known keys and the checks cannot drift apart.

enum class Kind { integer, positive, non_negative, name };
struct SettingRule {
  const char* key;
  Kind kind;
  int Settings::*int_member;
  double Settings::*double_member;
  std::string Settings::*string_member;
  int lo, hi;  // integers only
};

constexpr SettingRule int_rule(const char* key, int Settings::*m, int lo, int hi) {
  return {key, Kind::integer, m, nullptr, nullptr, lo, hi};
}
constexpr SettingRule real_rule(const char* key, Kind kind, double Settings::*m) {
  return {key, kind, nullptr, m, nullptr, 0, 0};
}
constexpr SettingRule name_rule(const char* key, std::string Settings::*m) {
  return {key, Kind::name, nullptr, nullptr, m, 0, 0};
}

const SettingRule kSettingRules[] = {
    int_rule("order", &Settings::order, 2, 4),
    int_rule("samples_per_piece", &Settings::samples_per_piece, 1, 1024),
    name_rule("attitude_map", &Settings::attitude_map),
    name_rule("solver", &Settings::solver),
    real_rule("time_weight", Kind::positive, &Settings::time_weight),
    real_rule("piece_length", Kind::positive, &Settings::piece_length),
    int_rule("min_pieces_per_polytope", &Settings::min_pieces_per_polytope, 1, 1000),
    real_rule("safety_margin", Kind::non_negative, &Settings::safety_margin),
    int_rule("max_iterations", &Settings::max_iterations, 1, INT_MAX),
    real_rule("time_limit", Kind::positive, &Settings::time_limit),
    real_rule("gradient_tolerance", Kind::positive, &Settings::gradient_tolerance),
    real_rule("function_tolerance", Kind::positive, &Settings::function_tolerance),
    int_rule("memory", &Settings::memory, 1, 1024),
    // 0 switches the |xi| conditioning term off; the objective is invariant to |xi| anyway.
    real_rule("waypoint_norm_weight", Kind::non_negative, &Settings::waypoint_norm_weight),
    name_rule("inner_waypoints", &Settings::inner_waypoints),  // "free" or "hull", below
    real_rule("constraint_tolerance", Kind::positive, &Settings::constraint_tolerance),
    real_rule("check_corridor_tolerance", Kind::positive, &Settings::check_corridor_tolerance),
    real_rule("check_limit_tolerance", Kind::positive, &Settings::check_limit_tolerance),
    int_rule("feasibility_rounds", &Settings::feasibility_rounds, 0, 1000),
    // "> 1" is checked by Planner (the rules know positive and non-negative only).
    real_rule("feasibility_growth", Kind::positive, &Settings::feasibility_growth),
    real_rule("feasibility_time", Kind::positive, &Settings::feasibility_time),
    int_rule("feasibility_refinement", &Settings::feasibility_refinement, 0, 3),
    int_rule("threads", &Settings::threads, 0, 1024),
};

Settings read_settings(const Reader& r, const json& doc);

}  // namespace

Vehicle parse_vehicle(const json& vehicle, const std::string& source_name,
                      const std::string& base_dir) {
  return read_vehicle(Reader(source_name), json{{"vehicle", vehicle}}, base_dir);
}

Settings parse_settings(const json& settings, const std::string& source_name) {
  return read_settings(Reader(source_name), json{{"settings", settings}});
}

const std::vector<std::string>& setting_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const auto& rule : kSettingRules) k.push_back(rule.key);
    return k;
  }();
  return keys;
}

namespace {

Settings read_settings(const Reader& r, const json& doc) {
  Settings s;
  const json* v = Reader::find(doc, "settings");
  if (!v) return s;
  const std::string f = "settings";
  r.expect_object(*v, f);
  r.only_known_keys(*v, f, setting_keys());
  for (const auto& rule : kSettingRules) {
    const json* x = Reader::find(*v, rule.key);
    if (!x) continue;
    const std::string fk = join(f, rule.key);
    switch (rule.kind) {
      case Kind::integer:
        if (rule.int_member == &Settings::order) {  // the one with a message of its own
          const double d = r.number(*x, fk);
          if (d != std::floor(d) || d < rule.lo || d > rule.hi)
            r.fail(fk, "unsupported order " + x->dump() + " (supported: 2, 3, 4)");
        }
        s.*rule.int_member = r.integer(*x, fk, rule.lo, rule.hi);
        break;
      case Kind::positive: s.*rule.double_member = r.positive(*x, fk); break;
      case Kind::non_negative: s.*rule.double_member = r.non_negative(*x, fk); break;
      case Kind::name: s.*rule.string_member = r.name(*x, fk); break;
    }
  }
  if (!is_inner_waypoints_mode(s.inner_waypoints))
    r.fail("settings.inner_waypoints",
           "must be \"free\" or \"hull\" (got \"" + s.inner_waypoints + "\")");
  return s;
}

}  // namespace

void check_registered_names(const ProblemSpec& spec) {
  register_builtins();
  const Reader r(spec.source);
  for (const TermSpec& t : spec.penalties) {
    if (!penalties().contains(t.type))
      r.fail(join(t.field, "type"),
             "unknown penalty '" + t.type + "' (known: " + penalties().known() + ")");
  }
  if (!attitude_maps().contains(spec.settings.attitude_map)) {
    r.fail("settings.attitude_map", "unknown attitude map '" + spec.settings.attitude_map +
                                        "' (known: " + attitude_maps().known() + ")");
  }
  if (!solvers().contains(spec.settings.solver))
    r.fail("settings.solver", solvers().unknown(spec.settings.solver));
}

ProblemSpec parse_problem(const json& doc, const std::string& source_name,
                          const std::string& base_dir) {
  register_builtins();
  const Reader r(source_name);
  if (!doc.is_object()) {
    r.fail("", std::string("must be a JSON object with \"format\": \"") + kProblemFormat +
                   "\" (got " + Reader::type_of(doc) + ")");
  }
  {
    const json* format = Reader::find(doc, "format");
    if (!format) r.fail("format", std::string("is required (expected \"") + kProblemFormat + "\")");
    const std::string version = r.text(*format, "format");
    if (version != kProblemFormat) {
      r.fail("format", "unsupported format \"" + capped(version) + "\" (expected \"" +
                           kProblemFormat + "\")");
    }
  }
  r.only_known_keys(doc, "", {"format", "name", "description", "vehicle", "gravity", "start",
                              "goal", "corridor", "corridor_joints", "penalties", "plugins",
                              "settings"});
  for (const char* key : {"name", "description"})
    if (const json* x = Reader::find(doc, key)) r.text(*x, key, /*allow_empty=*/true);

  ProblemSpec spec;
  spec.source = source_name;
  spec.vehicle = read_vehicle(r, doc, base_dir);
  if (const json* g = Reader::find(doc, "gravity")) spec.gravity = r.non_negative(*g, "gravity");
  spec.start = read_boundary(r, doc, "start");
  spec.goal = read_boundary(r, doc, "goal");
  spec.corridor = read_corridor(r, doc);
  spec.corridor_joints = read_corridor_joints(r, doc);
  spec.penalties = read_penalties(r, doc);
  if (const json* p = Reader::find(doc, "plugins")) r.at_most(*p, "plugins", kMaxPlugins, "plugins");
  spec.plugins = read_plugins(r, doc, base_dir);
  spec.settings = read_settings(r, doc);
  // With plugins, a name may be one they register: the loader checks after loading them.
  if (spec.plugins.empty()) check_registered_names(spec);
  return spec;
}

void load_problem_plugins(const ProblemSpec& spec) {
  if (spec.plugins.empty()) return;
  load_plugins(spec.plugins, spec.source, "plugins");
  check_registered_names(spec);
}

ProblemSpec read_problem_file(const std::string& path) {
  const json doc = read_json_file(path);
  ProblemSpec spec = parse_problem(doc, path, std::filesystem::path(path).parent_path().string());
  // Reading loads nothing: a problem with plugins has its names checked by whoever loads them
  // (load_problem_plugins, plugins/plugin_loader.hpp, as the command line does).
  return spec;
}

}  // namespace omnitraj
