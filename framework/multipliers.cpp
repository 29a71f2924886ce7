#include "framework/multipliers.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <utility>

namespace lobatto {

namespace {

using FamilyKey = std::pair<std::string, std::string>;  // (phase, family)

// Each point's share of the family's span: half the distance between its neighbours (the
// trapezoid rule's weights on the family's own points); 1 for a family of one point.
std::vector<double> point_weights(const std::vector<double>& tau) {
  std::vector<size_t> order(tau.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return tau[a] < tau[b]; });
  std::vector<double> w(tau.size(), 1.0);
  if (tau.size() < 2) return w;
  for (size_t k = 0; k < order.size(); ++k) {
    const double before = k > 0 ? tau[order[k - 1]] : tau[order[k]];
    const double after = k + 1 < order.size() ? tau[order[k + 1]] : tau[order[k]];
    w[order[k]] = 0.5 * (after - before);
  }
  return w;
}

// The given weights where every point has one, else the spacing's.
std::vector<double> weights(const std::vector<double>& tau, const std::vector<double>& given) {
  for (double w : given)
    if (!std::isfinite(w)) return point_weights(tau);
  return given;
}

// A family's values as a function of tau: its samples (tau, density), sorted.
struct Samples {
  std::vector<std::pair<double, double>> points;
  double at(double t) const {
    const auto above =
        std::lower_bound(points.begin(), points.end(), std::pair<double, double>{t, -INFINITY});
    if (above == points.end()) return points.back().second;
    if (above == points.begin() || above->first == t) return above->second;
    const auto below = std::prev(above);
    const double f = (t - below->first) / (above->first - below->first);
    return below->second + f * (above->second - below->second);
  }
};

// The densities of one kind of value (rows, lower bounds, upper bounds) of every family.
class FamilyTable {
 public:
  void add(const MultiplierPlace& p, double value) {
    auto& f = families_[{p.phase, p.family}];
    f.tau.push_back(p.tau);
    f.value.push_back(value);
    f.weight.push_back(p.weight);
    f.density = p.density;
  }
  // Densities from shares, then sorted (called once, after every add).
  void finish() {
    for (auto& [key, f] : families_) {
      const std::vector<double> w =
          f.density ? std::vector<double>(f.tau.size(), 1.0) : weights(f.tau, f.weight);
      for (size_t k = 0; k < f.tau.size(); ++k)
        if (w[k] > 0) f.samples.points.push_back({f.tau[k], f.value[k] / w[k]});
      std::stable_sort(f.samples.points.begin(), f.samples.points.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
    }
  }
  const Samples* find(const MultiplierPlace& p) const {
    const auto it = families_.find({p.phase, p.family});
    return it == families_.end() || it->second.samples.points.empty() ? nullptr : &it->second.samples;
  }

 private:
  struct Family {
    std::vector<double> tau, value, weight;
    bool density = false;
    Samples samples;
  };
  std::map<FamilyKey, Family> families_;
};

// The weights of the target's rows (or variables) along the phase, by family.
std::vector<double> target_weights(const std::vector<MultiplierPlace>& places) {
  std::map<FamilyKey, std::vector<size_t>> members;
  for (size_t i = 0; i < places.size(); ++i)
    if (places[i].along_phase() && !places[i].density)
      members[{places[i].phase, places[i].family}].push_back(i);
  std::vector<double> w(places.size(), 1.0);
  for (const auto& [key, rows] : members) {
    std::vector<double> tau, given;
    for (size_t i : rows) tau.push_back(places[i].tau), given.push_back(places[i].weight);
    const std::vector<double> share = weights(tau, given);
    for (size_t k = 0; k < rows.size(); ++k) w[rows[k]] = share[k];
  }
  return w;
}

}  // namespace

CarriedMultipliers carry_multipliers(const SolutionMultipliers& from,
                                     const std::vector<std::string>& row_names,
                                     const std::vector<MultiplierPlace>& row_places,
                                     const std::vector<std::string>& variable_names,
                                     const std::vector<MultiplierPlace>& variable_places) {
  CarriedMultipliers c;
  c.lambda.assign(row_names.size(), 0.0);
  c.bound_lower.assign(variable_names.size(), 0.0);
  c.bound_upper.assign(variable_names.size(), 0.0);
  FamilyTable rows, lower, upper;
  std::map<std::string, double> row_by_name;
  std::map<std::string, std::pair<double, double>> bound_by_name;
  for (const auto& r : from.constraints) {
    if (r.place.along_phase()) rows.add(r.place, r.value);
    row_by_name[r.name] = r.value;
  }
  // The same NLP: the same rows by name (in any order: a file lists the defects apart).
  c.same_nlp = from.constraints.size() == row_names.size();
  for (size_t j = 0; c.same_nlp && j < row_names.size(); ++j)
    c.same_nlp = row_by_name.count(row_names[j]) > 0;
  for (const auto& b : from.bounds) {
    if (b.place.along_phase()) lower.add(b.place, b.lower), upper.add(b.place, b.upper);
    bound_by_name[b.name] = {b.lower, b.upper};
  }
  rows.finish();
  lower.finish();
  upper.finish();

  const std::vector<double> row_weight = target_weights(row_places);
  for (size_t j = 0; j < row_names.size(); ++j) {
    const MultiplierPlace& p = row_places[j];
    const auto named = row_by_name.find(row_names[j]);
    if (c.same_nlp) {
      c.lambda[j] = named->second;
    } else if (p.along_phase()) {
      const Samples* s = rows.find(p);
      if (s)
        c.lambda[j] = s->at(p.tau) * row_weight[j], ++c.by_place;
      else
        ++c.missing;
    } else if (p.family.empty() && named != row_by_name.end()) {
      c.lambda[j] = named->second, ++c.by_name;
    } else {
      ++c.missing;
    }
  }
  const std::vector<double> variable_weight = target_weights(variable_places);
  for (size_t i = 0; i < variable_names.size(); ++i) {
    const MultiplierPlace& p = variable_places[i];
    const auto named = bound_by_name.find(variable_names[i]);
    if ((c.same_nlp || p.family.empty()) && named != bound_by_name.end()) {
      c.bound_lower[i] = named->second.first;
      c.bound_upper[i] = named->second.second;
    } else if (p.along_phase()) {
      const Samples* lo = lower.find(p);
      const Samples* hi = upper.find(p);
      if (lo) c.bound_lower[i] = std::max(0.0, lo->at(p.tau) * variable_weight[i]);
      if (hi) c.bound_upper[i] = std::max(0.0, hi->at(p.tau) * variable_weight[i]);
    }
  }
  return c;
}

}  // namespace lobatto
