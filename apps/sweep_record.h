// The result record of one sweep point (DIR/points/<id>/result.json, "lobatto-sweep-point/1"),
// written last and atomically, so a point whose record exists and parses is complete; and
// sweep.csv, which is made from the records alone (so a rerun rewrites it byte for byte).
#pragma once

#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lobatto {

struct PointRecord {
  std::string id;
  std::vector<std::pair<std::string, std::string>> settings;  // the grid's, in axis order
  std::string status;  // a SolveStatus name, "error" (the solve threw) or "crashed" (the process died)
  // "default", "neighbour:<id>", "bisection:<id>:<n>" (n intermediate solves between the
  // neighbour and the point) or "default-after-neighbour"
  std::string start;
  double objective = std::numeric_limits<double>::quiet_NaN();
  int iterations = 0;
  double wall_seconds = 0;  // the point's process, start to record
  double max_verification_error = std::numeric_limits<double>::quiet_NaN();  // NaN: not verified
  std::map<std::string, double> summary;  // the numeric fields of the problem's summary
  std::string message;                    // the solver's words, the error, or the signal
  std::string sweep;                      // the sweep's identity (SweepPlan::identity_hash) it belongs to
  std::string solution;                   // FNV-1a of the point's solution.json as written, "" without one
  bool transient = false;                 // the point ran out of memory: worth one more attempt
  int attempts = 1;
  // The iterations of a cold solve along this point's chain of warm starts: its own (first pass)
  // when it started from the default guess, else its neighbour's; 0 when unknown. A warm start
  // that needs more is a step too large (apps/sweep_continuation.h).
  int cold_iterations = 0;

  bool converged() const { return status == "optimal"; }
  // Crashed and interrupted points are redone by a rerun, a transient failure once more; every
  // other status is final.
  bool final() const {
    return status != "crashed" && status != "interrupted" && !(transient && attempts < 2);
  }
};

nlohmann::json record_json(const PointRecord& record);
// The checksum of the file at `path`, "" when it cannot be read.
std::string file_checksum(const std::string& path);
// The record in `text`, or none when it is not a complete lobatto-sweep-point/1 record.
std::optional<PointRecord> parse_record(const std::string& text);
// The record at `path`, or none when the file is missing, unreadable, or not a complete record.
std::optional<PointRecord> read_record(const std::string& path);
void write_record(const PointRecord& record, const std::string& path);  // atomically

// sweep.csv: id, the grid keys, status, start, objective, iterations, wall_seconds,
// max_verification_error, the summary fields (the union over the rows, by name), message.
std::string sweep_csv(const std::vector<std::string>& keys, const std::vector<const PointRecord*>& rows);

}  // namespace lobatto
