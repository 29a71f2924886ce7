#include "apps/sweep_ledger.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "apps/sweep_record.h"
#include "driver/solution_io.h"
#include "framework/errors.h"

namespace lobatto {

namespace {

// The first field in which two sweep.json identities differ, for the message.
std::string first_difference(const nlohmann::json& stored, const nlohmann::json& now) {
  for (const auto& [k, v] : now.items())
    if (!stored.contains(k) || stored[k] != v)
      return k + " is " + (stored.contains(k) ? stored[k].dump() : std::string("missing")) + " there, " +
             v.dump() + " now";
  return "an extra field there";
}

}  // namespace

SweepLedger::SweepLedger(const SweepPlan& plan)
    : plan_(plan), records_(plan.points.size()), fresh_(plan.points.size(), false) {
  namespace fs = std::filesystem;
  const std::string& out = plan.out;
  try {
    fs::create_directories(out + "/points");
  } catch (const fs::filesystem_error& e) {
    throw InputError("cannot create '" + out + "/points': " + e.code().message());
  }
  lock_fd_ = open((out + "/.sweep.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw InputError("cannot open '" + out + "/.sweep.lock'");
  if (flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    close(lock_fd_);
    throw InputError("another sweep is running in '" + out + "' (it holds " + out +
                     "/.sweep.lock); wait for it or use another --out");
  }
  const std::string identity_path = out + "/sweep.json";
  const nlohmann::json identity = plan.identity();
  const std::string sweep_hash = plan.identity_hash();
  if (fs::exists(identity_path)) {
    nlohmann::json stored;
    try {  // the whole file: trailing text after the JSON makes it not a sweep.json
      std::ifstream f(identity_path, std::ios::binary);
      std::ostringstream text;
      text << f.rdbuf();
      stored = nlohmann::json::parse(text.str());
    } catch (const std::exception&) {
      stored = nullptr;
    }
    if (!stored.is_object() || stored.value("format", nlohmann::json()) != "lobatto-sweep/1")
      throw InputError("'" + identity_path + "' is not a lobatto-sweep/1 file; use another --out");
    if (stored != identity)
      throw InputError("'" + out + "' holds another sweep (" + first_difference(stored, identity) +
                       "); rerun it with the same options, or use another --out");
  } else {
    write_file_atomically(identity_path, identity.dump(1) + "\n");
  }
  for (size_t i = 0; i < plan.points.size(); ++i) {
    auto r = read_record(plan.record_path(i));
    // A record of another point (a hash collision, a hand-copied folder), of another sweep (its
    // sweep.json deleted and the folder reused with other options), or whose solution.json is not
    // the one it wrote (truncated, deleted, replaced) is not trusted: the point is solved again.
    if (!r || r->id != plan.points[i].id || r->settings != plan.points[i].settings) continue;
    if (r->sweep != sweep_hash) continue;
    if (!r->solution.empty() && file_checksum(plan.solution_path(i)) != r->solution) continue;
    if (r->final()) ++skipped_;
    records_[i] = std::move(*r);
  }
  csv_pending_ = true;
  flush();
}

SweepLedger::~SweepLedger() {
  if (lock_fd_ >= 0) close(lock_fd_);  // releases the lock
}

std::vector<size_t> SweepLedger::todo() const {
  std::vector<size_t> t;
  for (size_t i = 0; i < records_.size(); ++i)
    if (!records_[i] || !records_[i]->final()) t.push_back(i);
  return t;
}

std::optional<size_t> SweepLedger::neighbour_for(size_t i) const {
  return nearest_point(plan_.points, i, [&](size_t j) { return records_[j] && records_[j]->converged(); });
}

size_t SweepLedger::pick(const std::vector<size_t>& waiting, const std::vector<size_t>& running) const {
  auto distance = [&](size_t a, size_t b) {
    double d = 0;
    for (size_t k = 0; k < plan_.points[a].index.size(); ++k) {
      const double delta = double(plan_.points[a].index[k]) - double(plan_.points[b].index[k]);
      d += delta * delta;
    }
    return d;
  };
  // (distance, grid position): the order in which neighbour_for chooses, ties to the earlier point
  using Rank = std::pair<double, size_t>;
  size_t nearest = 0;  // none qualifying: the one of the nearest converged neighbour
  double nearest_distance = INFINITY;
  for (size_t k = 0; k < waiting.size() && k < kPickWindow; ++k) {
    const size_t i = waiting[k];
    const auto n = neighbour_for(i);
    const Rank converged = n ? Rank{distance(i, *n), *n} : Rank{INFINITY, 0};
    Rank busy{INFINITY, 0};
    for (size_t r : running) busy = std::min(busy, Rank{distance(i, r), r});
    if (converged < busy || !std::isfinite(busy.first)) return k;
    if (converged.first < nearest_distance) nearest = k, nearest_distance = converged.first;
  }
  return nearest;
}

void SweepLedger::record(size_t i, PointRecord r) {
  records_[i] = std::move(r);
  fresh_[i] = true;
  csv_pending_ = true;
  // Rewriting the whole file after every point would be quadratic in a large grid.
  if (std::chrono::steady_clock::now() - last_csv_ >= std::chrono::seconds(1)) flush();
}

void SweepLedger::flush() {
  if (!csv_pending_) return;
  std::vector<const PointRecord*> rows;
  for (const auto& r : records_)
    if (r) rows.push_back(&*r);
  write_file_atomically(plan_.out + "/sweep.csv", sweep_csv(plan_.keys(), rows));
  last_csv_ = std::chrono::steady_clock::now();
  csv_pending_ = false;
}

// An interrupted point is neither done nor failed: a rerun solves it.
size_t SweepLedger::done() const {
  size_t n = 0;
  for (size_t i = 0; i < records_.size(); ++i)
    n += records_[i] && (records_[i]->final() || fresh_[i]) && records_[i]->status != "interrupted";
  return n;
}

size_t SweepLedger::failed() const {
  size_t n = 0;
  for (size_t i = 0; i < records_.size(); ++i)
    n += records_[i] && (records_[i]->final() || fresh_[i]) && !records_[i]->converged() &&
         records_[i]->status != "interrupted";
  return n;
}

bool SweepLedger::all_converged() const {
  for (const auto& r : records_)
    if (!r || !r->converged()) return false;
  return true;
}

}  // namespace lobatto
