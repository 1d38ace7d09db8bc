#include "io/matches.h"

#include <cmath>
#include <limits>

#include "core/error.h"

namespace pfc {

namespace {

std::vector<Feature> features_from_json(const json& arr, const std::string& path) {
  if (!arr.is_array()) refuse(path, "\"features\" is not an array");
  std::vector<Feature> features;
  for (const json& f : arr) {
    Feature x;
    x.vertex = integer_of(require(f, "vertex", path), "vertex", path);
    const json& t = require(f, "type", path);
    if (!t.is_string()) refuse(path, "feature \"type\" is not a string");
    try {
      x.type = parse_feature_type(t.get<std::string>());
    } catch (const Error& e) {
      refuse(path, e.what());
    }
    if (f.contains("value") && f["value"].is_number()) x.value = f["value"].get<double>();
    if (f.contains("persistence") && f["persistence"].is_number())
      x.persistence = f["persistence"].get<double>();
    features.push_back(x);
  }
  return features;
}

json features_to_json(const std::vector<Feature>& features) {
  json arr = json::array();
  for (const Feature& x : features)
    arr.push_back(json{{"vertex", x.vertex},
                       {"type", to_string(x.type)},
                       {"value", x.value},
                       {"persistence", x.persistence}});
  return arr;
}

// n x n matrix; null entries are unreachable (+inf).
Eigen::MatrixXd square_from_json(const json& arr, size_t n, const std::string& key,
                                 const std::string& path) {
  if (!arr.is_array() || arr.size() != n)
    refuse(path, "\"" + key + "\" must be an array of " + std::to_string(n) + " rows");
  Eigen::MatrixXd m(n, n);
  for (size_t i = 0; i < n; ++i) {
    if (!arr[i].is_array() || arr[i].size() != n)
      refuse(path, "\"" + key + "\" row " + std::to_string(i) + " must have " + std::to_string(n) +
             " entries");
    for (size_t j = 0; j < n; ++j)
      m(i, j) = arr[i][j].is_null() ? std::numeric_limits<double>::infinity()
                                    : number_of(arr[i][j], key, path);
  }
  return m;
}

// rows x (any common length) matrix; null entries are +inf.
Eigen::MatrixXd rows_from_json(const json& arr, size_t rows, const std::string& key,
                               const std::string& path) {
  if (!arr.is_array() || arr.size() != rows)
    refuse(path, "\"" + key + "\" must be an array of " + std::to_string(rows) + " rows");
  const size_t cols = rows == 0 || !arr[0].is_array() ? 0 : arr[0].size();
  Eigen::MatrixXd m(rows, cols);
  for (size_t i = 0; i < rows; ++i) {
    if (!arr[i].is_array() || arr[i].size() != cols)
      refuse(path, "\"" + key + "\" row " + std::to_string(i) + " must have " + std::to_string(cols) +
             " entries");
    for (size_t j = 0; j < cols; ++j)
      m(i, j) = arr[i][j].is_null() ? std::numeric_limits<double>::infinity()
                                    : number_of(arr[i][j], key, path);
  }
  return m;
}

// The optional observer block of a side (matching/features.h): both matrices or none.
void observers_from_json(const json& doc, FeatureSide& side, const std::string& path) {
  const bool has_d = doc.contains("observer_distances"), has_b = doc.contains("observer_bearings");
  if (!has_d && !has_b) return;
  if (has_d != has_b) refuse(path, "\"observer_distances\" and \"observer_bearings\" come together");
  const size_t n = side.features.size();
  side.observer_distances = rows_from_json(doc["observer_distances"], n, "observer_distances", path);
  side.observer_bearings = rows_from_json(doc["observer_bearings"], n, "observer_bearings", path);
  if (side.observer_distances.cols() != side.observer_bearings.cols())
    refuse(path, "\"observer_distances\" and \"observer_bearings\" have different numbers of observers");
}

json square_to_json(const Eigen::MatrixXd& m) {
  json arr = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      row.push_back(std::isfinite(m(i, j)) ? json(m(i, j)) : json(nullptr));
    arr.push_back(row);
  }
  return arr;
}

json side_to_json(const FeatureSide& side) {
  json j{{"source", side.source},
         {"scale", side.scale},
         {"features", features_to_json(side.features)},
         {"geodesics", square_to_json(side.geodesics)}};
  if (side.bearings.size() > 0) j["bearings"] = square_to_json(side.bearings);
  if (side.observer_distances.size() > 0) {
    j["observer_distances"] = square_to_json(side.observer_distances);
    j["observer_bearings"] = square_to_json(side.observer_bearings);
  }
  return j;
}

FeatureSide side_from_json(const json& s, const MeshInfo& mesh, const std::string& path) {
  FeatureSide side;
  side.mesh = mesh;
  if (s.contains("source") && s["source"].is_string()) side.source = s["source"].get<std::string>();
  side.scale = number_of(require(s, "scale", path), "scale", path);
  side.features = features_from_json(require(s, "features", path), path);
  side.geodesics = square_from_json(require(s, "geodesics", path), side.features.size(),
                                    "geodesics", path);
  if (s.contains("bearings"))
    side.bearings = square_from_json(s["bearings"], side.features.size(), "bearings", path);
  observers_from_json(s, side, path);
  return side;
}

std::string origin_name(PairOrigin origin) {
  switch (origin) {
    case PairOrigin::Assignment: return "assignment";
    case PairOrigin::Completion: return "completion";
    case PairOrigin::Alternative: return "alternative";
    case PairOrigin::Dense: return "dense";
  }
  return "assignment";
}

json pairs_to_json(const std::vector<MatchPair>& pairs, const Matches& m) {
  json arr = json::array();
  for (const MatchPair& p : pairs) {
    const Feature& fa = m.a.features.at(p.pair.a);
    const Feature& fb = m.b.features.at(p.pair.b);
    json j{{"a", p.pair.a},
           {"b", p.pair.b},
           {"vertex_a", fa.vertex},
           {"vertex_b", fb.vertex},
           {"type_a", to_string(fa.type)},
           {"type_b", to_string(fb.type)},
           {"cost", p.cost},
           {"origin", origin_name(p.origin)}};
    if (p.score >= 0) j["score"] = p.score;
    arr.push_back(j);
  }
  return arr;
}

std::vector<MatchPair> pairs_from_json(const json& arr, const Matches& m, const std::string& path) {
  if (!arr.is_array()) refuse(path, "\"pairs\" is not an array");
  std::vector<MatchPair> pairs;
  for (const json& j : arr) {
    MatchPair p;
    p.pair.a = integer_of(require(j, "a", path), "a", path);
    p.pair.b = integer_of(require(j, "b", path), "b", path);
    if (p.pair.a < 0 || p.pair.a >= static_cast<int>(m.a.features.size()) || p.pair.b < 0 ||
        p.pair.b >= static_cast<int>(m.b.features.size()))
      refuse(path, "pair (" + std::to_string(p.pair.a) + ", " + std::to_string(p.pair.b) +
             ") indexes outside the feature lists");
    if (j.contains("cost") && j["cost"].is_number()) p.cost = j["cost"].get<double>();
    if (j.contains("score") && j["score"].is_number()) p.score = j["score"].get<double>();
    if (j.contains("origin") && j["origin"].is_string()) {
      const std::string o = j["origin"].get<std::string>();
      if (o == "assignment")
        p.origin = PairOrigin::Assignment;
      else if (o == "completion")
        p.origin = PairOrigin::Completion;
      else if (o == "alternative")
        p.origin = PairOrigin::Alternative;
      else if (o == "dense")
        p.origin = PairOrigin::Dense;
      else
        refuse(path, "unknown pair origin \"" + o + "\"");
    }
    pairs.push_back(p);
  }
  return pairs;
}

}  // namespace

std::string to_string(FeatureType type) { return type == FeatureType::Min ? "min" : "max"; }

FeatureType parse_feature_type(const std::string& name) {
  if (name == "min" || name == "minimum") return FeatureType::Min;
  if (name == "max" || name == "maximum") return FeatureType::Max;
  throw Error("unknown feature type \"" + name + "\" (expected min or max)");
}

Descriptors read_descriptors(const std::string& path) {
  const json doc = read_document(path, "pfc.descriptors", 1);
  Descriptors d;
  d.side.mesh = mesh_info_from_json(require(doc, "mesh", path), path);
  d.side.source = path;
  d.side.features = features_from_json(require(doc, "features", path), path);
  d.side.scale = number_of(require(doc, "scale", path), "scale", path);
  if (!(d.side.scale > 0)) refuse(path, "\"scale\" must be > 0");
  const size_t n = d.side.features.size();
  d.side.geodesics = square_from_json(require(doc, "geodesics", path), n, "geodesics", path);
  if (doc.contains("bearings")) d.side.bearings = square_from_json(doc["bearings"], n, "bearings", path);
  observers_from_json(doc, d.side, path);
  std::string unit = "mesh";
  if (doc.contains("geodesics_unit") && doc["geodesics_unit"].is_string())
    unit = doc["geodesics_unit"].get<std::string>();
  if (unit == "scale")
    d.side.geodesics *= d.side.scale;
  else if (unit != "mesh")
    refuse(path, "unknown \"geodesics_unit\" \"" + unit + "\" (expected mesh or scale)");
  const json& vectors = require(doc, "vectors", path);
  if (!vectors.is_array() || vectors.size() != n)
    refuse(path, "\"vectors\" must hold one vector per feature (" + std::to_string(n) + ")");
  for (const json& v : vectors) {
    if (!v.is_array()) refuse(path, "a feature vector is not an array");
    std::vector<double> f;
    for (const json& x : v) f.push_back(number_of(x, "vectors", path));
    if (!d.vectors.empty() && f.size() != d.vectors.front().size())
      refuse(path, "feature vectors of different lengths");
    d.vectors.push_back(std::move(f));
  }
  for (const Feature& x : d.side.features)
    if (x.vertex < 0 || x.vertex >= d.side.mesh.n_vertices)
      refuse(path, "feature vertex " + std::to_string(x.vertex) + " out of range");
  d.components = components_from_document(doc, path);
  return d;
}

namespace {

// The rows of a matrix with kUnreachable as null.
json rows_to_json(const std::vector<std::vector<double>>& matrix) {
  json arr = json::array();
  for (const auto& row : matrix) {
    json r = json::array();
    for (double g : row) r.push_back(g == kUnreachable ? json(nullptr) : json(g));
    arr.push_back(r);
  }
  return arr;
}

}  // namespace

void write_descriptors(const std::string& path, const FeaturePoints& features,
                       const SampleResult& samples, const FeaturesResult& result,
                       const MeshInfo& mesh, Producer producer) {
  const DescriptorResult& d = result.descriptors;
  producer.params["scale"] = "sqrt_surface_area";
  producer.params["proxy"] =
      result.proxy_from.empty()
          ? json(nullptr)
          : json{{"n_vertices", result.proxy_n_vertices}, {"n_faces", result.proxy_n_faces}, {"from", result.proxy_from}};
  json doc = make_envelope("pfc.descriptors", 1, producer, &mesh);
  if (result.n_ignored_features == 0) {
    doc["features"] = features.entries;
  } else {
    json kept = json::array();
    for (int i : result.feature_index) kept.push_back(features.entries.at(static_cast<size_t>(i)));
    doc["features"] = kept;
  }
  doc["mesh_components"] = to_json(result.components);
  doc["mesh_components"]["n_features_ignored"] = result.n_ignored_features;
  doc["mesh_components"]["n_samples_ignored"] = result.n_ignored_samples;
  doc["scale"] = d.scale;
  doc["scale_definition"] = "sqrt_surface_area";
  doc["vectors"] = d.vectors;
  doc["geodesics"] = rows_to_json(d.geodesics);
  doc["bearings"] = rows_to_json(d.bearings);
  if (!d.observer_distances.empty() && !d.observer_distances.front().empty()) {
    doc["observer_distances"] = rows_to_json(d.observer_distances);
    doc["observer_bearings"] = rows_to_json(d.observer_bearings);
  }
  doc["geodesics_unit"] = "mesh";
  doc["samples"] = result.n_ignored_samples == 0 ? samples.samples : result.samples;
  write_document(path, doc);
}

json matches_to_json(const Matches& m, const Producer& producer) {
  json doc = make_envelope("pfc.matches", 1, producer, nullptr);
  doc["meshes"] = json{{"a", to_json(m.a.mesh)}, {"b", to_json(m.b.mesh)}};
  doc["stage"] = m.stage;
  doc["n_pairs"] = m.pairs.size();
  doc["pairs"] = pairs_to_json(m.pairs, m);
  if (m.stage == "sigma2" || !m.rejected.empty()) doc["rejected"] = pairs_to_json(m.rejected, m);
  if (m.stage == "sigma1" && !m.alternatives.empty()) doc["alternatives"] = pairs_to_json(m.alternatives, m);
  if (m.stage == "sigma2" && !m.proposals.empty()) {
    json arr = json::array();
    for (const std::vector<MatchPair>& k : m.proposals) arr.push_back(pairs_to_json(k, m));
    doc["proposals"] = arr;
  }
  std::vector<char> used_a(m.a.features.size(), 0), used_b(m.b.features.size(), 0);
  for (const MatchPair& p : m.pairs) used_a.at(p.pair.a) = used_b.at(p.pair.b) = 1;
  json un_a = json::array(), un_b = json::array();
  for (size_t i = 0; i < used_a.size(); ++i)
    if (!used_a[i]) un_a.push_back(i);
  for (size_t i = 0; i < used_b.size(); ++i)
    if (!used_b[i]) un_b.push_back(i);
  doc["unmatched"] = json{{"a", un_a}, {"b", un_b}};
  doc["history"] = m.history;
  if (!m.warnings.empty()) doc["warnings"] = m.warnings;
  doc["summary"] = m.summary;
  doc["sides"] = json{{"a", side_to_json(m.a)}, {"b", side_to_json(m.b)}};
  return doc;
}

void write_matches(const std::string& path, const Matches& matches, const Producer& producer) {
  write_document(path, matches_to_json(matches, producer));
}

Matches read_matches(const std::string& path, const std::string& stage) {
  const json doc = read_document(path, "pfc.matches", 1);
  Matches m;
  const json& st = require(doc, "stage", path);
  if (!st.is_string()) refuse(path, "\"stage\" is not a string");
  m.stage = st.get<std::string>();
  if (m.stage != "sigma1" && m.stage != "sigma2" && m.stage != "sigma3")
    refuse(path, "unknown \"stage\" \"" + m.stage + "\" (expected sigma1, sigma2 or sigma3)");
  if (!stage.empty() && m.stage != stage)
    refuse(path, "holds " + m.stage + ", expected " + stage);
  const json& meshes = require(doc, "meshes", path);
  const json& sides = require(doc, "sides", path);
  m.a = side_from_json(require(sides, "a", path),
                       mesh_info_from_json(require(meshes, "a", path), path), path);
  m.b = side_from_json(require(sides, "b", path),
                       mesh_info_from_json(require(meshes, "b", path), path), path);
  m.pairs = pairs_from_json(require(doc, "pairs", path), m, path);
  if (doc.contains("rejected")) m.rejected = pairs_from_json(doc["rejected"], m, path);
  if (doc.contains("alternatives")) m.alternatives = pairs_from_json(doc["alternatives"], m, path);
  if (doc.contains("proposals")) {
    const json& arr = doc["proposals"];
    if (!arr.is_array()) refuse(path, "\"proposals\" is not an array");
    for (const json& k : arr) {
      m.proposals.push_back(pairs_from_json(k, m, path));
      std::vector<char> ua(m.a.features.size(), 0), ub(m.b.features.size(), 0);
      for (const MatchPair& p : m.proposals.back()) {
        if (ua[p.pair.a] || ub[p.pair.b]) refuse(path, "a proposal uses a feature point twice");
        ua[p.pair.a] = ub[p.pair.b] = 1;
      }
    }
  }
  if (doc.contains("history") && doc["history"].is_object()) m.history = doc["history"];
  // Informative, but a stage that extends the matches (pfc-pair) keeps it.
  if (doc.contains("summary") && doc["summary"].is_object()) m.summary = doc["summary"];
  if (doc.contains("warnings")) {
    const json& w = doc["warnings"];
    if (!w.is_array()) refuse(path, "\"warnings\" is not an array");
    for (const json& x : w)
      if (!x.is_object() || !x.contains("message") || !x["message"].is_string())
        refuse(path, "a warning is not an object with a \"message\"");
    m.warnings = w;
  }
  std::vector<char> used_a(m.a.features.size(), 0), used_b(m.b.features.size(), 0);
  for (const MatchPair& p : m.pairs) {
    if (used_a[p.pair.a] || used_b[p.pair.b])
      refuse(path, "a feature point is in two pairs (" + std::to_string(p.pair.a) + ", " +
             std::to_string(p.pair.b) + ")");
    used_a[p.pair.a] = used_b[p.pair.b] = 1;
  }
  return m;
}

}  // namespace pfc
