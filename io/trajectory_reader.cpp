#include "io/trajectory_reader.hpp"

#include <cmath>
#include <string>

#include "attitude/attitude_map.hpp"
#include "plugins/builtins.hpp"
#include "core/error.hpp"
#include "io/json_file.hpp"
#include "io/trajectory_writer.hpp"

static_assert(omnitraj::kMaxTrajectorySamples == omnitraj::kMaxWrittenSamples + 1,
              "the reader takes every file the writer writes");

namespace omnitraj {
namespace {

using nlohmann::json;

std::string kind(const json& v) { return v.is_number() ? "number" : v.type_name(); }

class Fields {
 public:
  explicit Fields(const std::string& file) : file_(file) {}
  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw InputError(file_, field, problem);
  }
  const json& required(const json& object, const std::string& key) const {
    auto it = object.find(key);
    if (it == object.end()) fail(key, "is required");
    return *it;
  }
  double number(const json& v, const std::string& field) const {
    if (!v.is_number())
      fail(field, "must be a finite number (got " + (v.is_null() ? "null" : kind(v)) + ")");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(field, "must be a finite number");
    return d;
  }
  // Strings here are names (messages and summaries quote them), so their length is bounded.
  std::string text(const json& v, const std::string& field) const {
    if (!v.is_string()) fail(field, "must be a string (got " + kind(v) + ")");
    const std::string& s = v.get_ref<const std::string&>();
    if (s.size() > kMaxNameLength)
      fail(field, "is " + std::to_string(s.size()) + " characters long, more than the " +
                      std::to_string(kMaxNameLength) + " allowed ('" + capped(s) + "')");
    return s;
  }

 private:
  const std::string& file_;
};

}  // namespace

TrajectoryFile parse_trajectory(const json& doc, const std::string& source) {
  const Fields r(source);
  if (!doc.is_object()) r.fail("", "must be a JSON object (got " + kind(doc) + ")");
  TrajectoryFile out;
  out.source = source;
  const std::string format = r.text(r.required(doc, "format"), "format");
  if (format != kTrajectoryFormat)
    r.fail("format", "must be \"" + std::string(kTrajectoryFormat) + "\" (got \"" + capped(format) +
                         "\")");
  out.attitude_map = r.text(r.required(doc, "attitude_map"), "attitude_map");
  if (auto it = doc.find("status"); it != doc.end()) out.status = r.text(*it, "status");
  if (auto it = doc.find("solver"); it != doc.end()) out.solver = r.text(*it, "solver");
  if (auto it = doc.find("verified"); it != doc.end()) {
    if (!it->is_boolean()) r.fail("verified", "must be true or false (got " + kind(*it) + ")");
    out.verified = it->get<bool>();
  }

  if (auto it = doc.find("samples"); it != doc.end() && it->is_array() &&
                                     it->size() > kMaxTrajectorySamples)
    r.fail("samples", "has " + std::to_string(it->size()) + " samples, more than the " +
                          std::to_string(kMaxTrajectorySamples) + " allowed");

  const json& pieces = r.required(doc, "pieces");
  if (!pieces.is_array() || pieces.empty())
    r.fail("pieces", "must be a non-empty array of pieces (got " +
                         (pieces.is_array() ? std::string("an empty array") : kind(pieces)) + ")");
  if (pieces.size() > static_cast<std::size_t>(kMaxTrajectoryPieces))
    r.fail("pieces", "has " + std::to_string(pieces.size()) + " pieces, more than the " +
                         std::to_string(kMaxTrajectoryPieces) + " allowed");
  const int M = static_cast<int>(pieces.size());
  out.durations.resize(M);
  out.piece_polytope.resize(M);
  for (int i = 0; i < M; ++i) {
    const std::string f = "pieces[" + std::to_string(i) + "]";
    const json& p = pieces[i];
    if (!p.is_object()) r.fail(f, "must be an object (got " + kind(p) + ")");
    auto need = [&](const char* key) -> const json& {
      auto it = p.find(key);
      if (it == p.end()) r.fail(f + "." + key, "is required");
      return *it;
    };
    const double T = r.number(need("duration"), f + ".duration");
    if (!(T > 0.0)) r.fail(f + ".duration", "must be > 0 (got " + json(T).dump() + ")");
    out.durations[i] = T;
    const double poly = r.number(need("polytope"), f + ".polytope");
    if (poly != std::floor(poly) || poly < 0 || poly > 1e9)
      r.fail(f + ".polytope", "must be a polytope index, an integer >= 0 (got " +
                                  json(poly).dump() + ")");
    out.piece_polytope[i] = static_cast<int>(poly);

    const json& c = need("coefficients");
    const std::string fc = f + ".coefficients";
    if (!c.is_array()) r.fail(fc, "must be an array of rows of 6 numbers (got " + kind(c) + ")");
    const int rows = static_cast<int>(c.size());
    if (i == 0) {
      // 2s rows for MINCO order s in [2, 8] (degree 3..15).
      if (rows % 2 != 0 || rows < 4 || rows > 16)
        r.fail(fc, "must have 2s rows for an order s from 2 to 8 (got " + std::to_string(rows) +
                       " rows)");
      out.order = rows / 2;
      out.coefficients.resize(static_cast<Eigen::Index>(rows) * M, 6);
    } else if (rows != 2 * out.order) {
      r.fail(fc, "must have " + std::to_string(2 * out.order) + " rows like pieces[0] (got " +
                     std::to_string(rows) + ")");
    }
    for (int k = 0; k < rows; ++k) {
      const std::string fr = fc + "[" + std::to_string(k) + "]";
      if (!c[k].is_array() || c[k].size() != 6)
        r.fail(fr, "must be an array of 6 numbers (p_x p_y p_z sigma_1 sigma_2 sigma_3)");
      for (int col = 0; col < 6; ++col)
        out.coefficients(static_cast<Eigen::Index>(rows) * i + k, col) =
            r.number(c[k][col], fr + "[" + std::to_string(col) + "]");
    }
  }
  out.duration = out.durations.sum();
  if (!std::isfinite(out.duration)) r.fail("pieces", "the durations add up to infinity");
  if (auto it = doc.find("duration"); it != doc.end()) {
    const double d = r.number(*it, "duration");
    if (std::abs(d - out.duration) > 1e-9 * std::max(1.0, out.duration))
      r.fail("duration", "is " + json(d).dump() + " s but the pieces add up to " +
                             json(out.duration).dump() + " s");
  }
  return out;
}

TrajectoryFile read_trajectory_file(const std::string& path) {
  // A long flight's file is large, but almost all of it is samples, which are not kept.
  JsonLimits limits;
  limits.max_bytes = kMaxTrajectoryFileBytes;
  limits.max_values = kMaxTrajectoryJsonValues;
  limits.drop_elements_of = "samples";
  return parse_trajectory(read_json_file(path, limits), path);
}

Trajectory make_trajectory(const TrajectoryFile& file, const ProblemSpec& problem) {
  register_builtins();
  const int polytopes = static_cast<int>(problem.corridor.size());
  for (std::size_t i = 0; i < file.piece_polytope.size(); ++i)
    if (file.piece_polytope[i] >= polytopes)
      throw InputError(file.source, "pieces[" + std::to_string(i) + "].polytope",
                       "is " + std::to_string(file.piece_polytope[i]) + " but the problem" +
                           (problem.source.empty() ? "" : " " + problem.source) + " has " +
                           std::to_string(polytopes) + " polytopes");
  return make_trajectory(file, problem.vehicle, problem.gravity);
}

Trajectory make_trajectory(const TrajectoryFile& file, const Vehicle& vehicle, double gravity) {
  register_builtins();
  std::shared_ptr<const AttitudeMap> map;
  try {
    map = attitude_maps().create(file.attitude_map);
  } catch (const UnknownNameError& e) {
    throw InputError(file.source, "attitude_map", e.what());
  }
  return Trajectory(file.order, file.coefficients, file.durations, file.piece_polytope,
                    std::move(map), vehicle, gravity);
}

}  // namespace omnitraj
