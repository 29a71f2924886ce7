#include "apps/sweep_record.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "driver/csv_field.h"
#include "driver/solution_io.h"

namespace lobatto {

namespace {

constexpr const char* kFormat = "lobatto-sweep-point/1";

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

double number_from(const nlohmann::json& j) {
  if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
  return j.get<double>();  // a json type_error for anything else
}

std::string csv_number(double v) {
  if (!std::isfinite(v)) return "";
  char b[40];
  std::snprintf(b, sizeof b, "%.12g", v);
  return b;
}

}  // namespace

nlohmann::json record_json(const PointRecord& r) {
  nlohmann::json settings = nlohmann::json::array();
  for (const auto& [k, v] : r.settings) settings.push_back({k, v});
  nlohmann::json summary = nlohmann::json::object();
  for (const auto& [k, v] : r.summary) summary[k] = number_or_null(v);
  return {{"format", kFormat},
          {"id", r.id},
          {"settings", settings},
          {"status", r.status},
          {"start", r.start},
          {"cold_iterations", r.cold_iterations},
          {"objective", number_or_null(r.objective)},
          {"iterations", r.iterations},
          {"wall_seconds", r.wall_seconds},
          {"max_verification_error", number_or_null(r.max_verification_error)},
          {"summary", summary},
          {"message", r.message},
          {"sweep", r.sweep},
          {"solution", r.solution},
          {"transient", r.transient},
          {"attempts", r.attempts}};
}

std::string file_checksum(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return "";
  std::ostringstream text;
  text << f.rdbuf();
  if (!f && !f.eof()) return "";
  return fnv1a64(text.str());
}

std::optional<PointRecord> parse_record(const std::string& text) {
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (!j.is_object() || !j.contains("format") || j["format"] != kFormat) return std::nullopt;
    PointRecord r;
    r.id = j.at("id").get<std::string>();
    for (const auto& kv : j.at("settings")) {
      if (!kv.is_array() || kv.size() != 2) return std::nullopt;
      r.settings.emplace_back(kv[0].get<std::string>(), kv[1].get<std::string>());
    }
    r.status = j.at("status").get<std::string>();
    r.start = j.at("start").get<std::string>();
    r.objective = number_from(j.at("objective"));
    r.iterations = j.at("iterations").get<int>();
    r.wall_seconds = j.at("wall_seconds").get<double>();
    r.max_verification_error = number_from(j.at("max_verification_error"));
    for (const auto& [k, v] : j.at("summary").items()) r.summary[k] = number_from(v);
    r.message = j.at("message").get<std::string>();
    // Records of an earlier lobatto have none of these: they belong to no sweep, so are redone.
    r.sweep = j.value("sweep", std::string());
    r.solution = j.value("solution", std::string());
    r.transient = j.value("transient", false);
    r.attempts = j.value("attempts", 1);
    r.cold_iterations = j.value("cold_iterations", 0);
    if (r.id.empty() || r.status.empty()) return std::nullopt;
    return r;
  } catch (const std::exception&) {  // not JSON, a missing field, a field of another type
    return std::nullopt;
  }
}

std::optional<PointRecord> read_record(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return std::nullopt;
  std::ostringstream text;
  text << f.rdbuf();
  if (!f && !f.eof()) return std::nullopt;  // e.g. a directory
  return parse_record(text.str());
}

void write_record(const PointRecord& record, const std::string& path) {
  write_file_atomically(path, record_json(record).dump(1) + "\n");
}

std::string sweep_csv(const std::vector<std::string>& keys, const std::vector<const PointRecord*>& rows) {
  std::set<std::string> summary_keys;
  for (const auto* r : rows)
    for (const auto& [k, v] : r->summary) summary_keys.insert(k);
  std::ostringstream csv;
  csv << "id";
  for (const auto& k : keys) csv << "," << csv_field(k);
  csv << ",status,start,objective,iterations,wall_seconds,max_verification_error";
  for (const auto& k : summary_keys) csv << "," << csv_field(k);
  csv << ",message\n";
  for (const auto* r : rows) {
    csv << csv_field(r->id);
    for (const auto& k : keys) {
      std::string v;
      for (const auto& [rk, rv] : r->settings)
        if (rk == k) v = rv;
      csv << "," << csv_field(v);
    }
    csv << "," << csv_field(r->status) << "," << csv_field(r->start) << "," << csv_number(r->objective) << ","
        << r->iterations << "," << csv_number(r->wall_seconds) << ","
        << csv_number(r->max_verification_error);
    for (const auto& k : summary_keys) {
      auto it = r->summary.find(k);
      csv << "," << (it == r->summary.end() ? "" : csv_number(it->second));
    }
    csv << "," << csv_field(r->message) << "\n";
  }
  return csv.str();
}

}  // namespace lobatto
