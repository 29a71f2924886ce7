// Transcriptions for the KKT structure study of docs/solvers.md ("The KKT matrix's structure"):
// the library's schemes with the other Hessian pattern, in separated form, or with the NLP's
// variables and rows in another order. They are registered only in the lobatto-kkt-study
// executable (the lobatto command with these added), so that `lobatto-kkt-study bench
// --transcriptions ...` compares them on any problem with every column of the bench table.
#include <algorithm>
#include <memory>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "transcriptions/collocation_nlp.h"
#include "transcriptions/transcription_registry.h"

namespace lobatto {
namespace {

CollocationScheme with_pattern(CollocationScheme sc, bool exact) {
  sc.exact_pattern = exact;
  sc.name += exact ? "-exact" : "-dense";
  return sc;
}

class RadauWithPattern : public Transcription {
 public:
  explicit RadauWithPattern(bool exact) : exact_(exact) {}
  std::unique_ptr<TranscribedNlp> transcribe(const Problem& problem) const override {
    const bool exact = exact_;
    return std::make_unique<CollocationNlp>(
        problem, [exact](int degree) { return with_pattern(radau_scheme(degree), exact); },
        RadauCollocation::kDefaultDegree);
  }
  int order() const override { return 2 * RadauCollocation::kDefaultDegree - 1; }
  int default_degree() const override { return RadauCollocation::kDefaultDegree; }

 private:
  bool exact_;
};

// order[i]: where item i of the inner NLP goes. Reversed, or a fixed shuffle.
std::vector<int> new_order(int n, bool shuffled, unsigned seed) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  if (shuffled)
    std::shuffle(order.begin(), order.end(), std::mt19937(seed));
  else
    std::reverse(order.begin(), order.end());
  return order;
}

std::vector<int> inverse(const std::vector<int>& order) {
  std::vector<int> inv(order.size());
  for (size_t i = 0; i < order.size(); ++i) inv[order[i]] = static_cast<int>(i);
  return inv;
}

// The inner NLP with its variables and rows renumbered: the same entries in the same order of
// values, at other rows and columns, so that only the matrix handed to the back end changes.
class RenumberedNlp : public TranscribedNlp {
 public:
  RenumberedNlp(std::unique_ptr<TranscribedNlp> inner, bool shuffled)
      : inner_(std::move(inner)),
        var_(new_order(inner_->num_variables(), shuffled, 29)),
        row_(new_order(inner_->num_constraints(), shuffled, 30)),
        var_inv_(inverse(var_)),
        row_inv_(inverse(row_)) {
    const int n = inner_->num_variables(), m = inner_->num_constraints();
    x_lower.resize(n);
    x_upper.resize(n);
    variable_scale_hint.assign(n, 0.0);
    for (int i = 0; i < n; ++i) {
      x_lower[var_[i]] = inner_->variable_lower()[i];
      x_upper[var_[i]] = inner_->variable_upper()[i];
      if (i < static_cast<int>(inner_->variable_scale_hint.size()))
        variable_scale_hint[var_[i]] = inner_->variable_scale_hint[i];
    }
    g_lower.resize(m);
    g_upper.resize(m);
    constraint_scale_hint.assign(m, 0.0);
    for (int j = 0; j < m; ++j) {
      g_lower[row_[j]] = inner_->constraint_lower()[j];
      g_upper[row_[j]] = inner_->constraint_upper()[j];
      if (j < static_cast<int>(inner_->constraint_scale_hint.size()))
        constraint_scale_hint[row_[j]] = inner_->constraint_scale_hint[j];
    }
    for (int k = 0; k < inner_->jacobian_nonzeros(); ++k) {
      jac_rows.push_back(row_[inner_->jacobian_rows()[k]]);
      jac_cols.push_back(var_[inner_->jacobian_cols()[k]]);
    }
    for (int k = 0; k < inner_->hessian_nonzeros(); ++k) {
      const int a = var_[inner_->hessian_rows()[k]], b = var_[inner_->hessian_cols()[k]];
      hess_rows.push_back(std::max(a, b));
      hess_cols.push_back(std::min(a, b));
    }
    xi_.resize(n);
    vi_.resize(n);
    ci_.resize(n);
    gi_.resize(m);
  }

  double objective(const double* x) override { return inner_->objective(in(x)); }
  void objective_gradient(const double* x, double* grad) override {
    inner_->objective_gradient(in(x), vi_.data());
    for (size_t i = 0; i < var_.size(); ++i) grad[var_[i]] = vi_[i];
  }
  void constraints(const double* x, double* g) override {
    inner_->constraints(in(x), gi_.data());
    for (size_t j = 0; j < row_.size(); ++j) g[row_[j]] = gi_[j];
  }
  void jacobian(const double* x, double* values) override { inner_->jacobian(in(x), values); }
  void hessian(const double* x, double sigma, const double* lambda, double* values) override {
    inner_->hessian(in(x), sigma, rows_in(lambda), values);
  }
  bool scaled_jacobian(const double* x, const double* row_scale, const double* col_scale,
                       double* values) override {
    return inner_->scaled_jacobian(in(x), rows_in(row_scale), columns_in(col_scale), values);
  }
  bool scaled_hessian(const double* x, double sigma, const double* lambda, const double* col_scale,
                      double* values) override {
    return inner_->scaled_hessian(in(x), sigma, rows_in(lambda), columns_in(col_scale), values);
  }
  void expect_hessian_with_jacobian(bool yes) override { inner_->expect_hessian_with_jacobian(yes); }
  std::string variable_name(int i) const override { return inner_->variable_name(var_inv_[i]); }
  std::string constraint_name(int j) const override { return inner_->constraint_name(row_inv_[j]); }

  std::vector<double> initial_point() const override { return out(inner_->initial_point()); }
  void set_initial_point(const Trajectory& guess) override { inner_->set_initial_point(guess); }
  Trajectory trajectory(const double* x) const override { return inner_->trajectory(in_copy(x).data()); }
  std::vector<int> segments() const override { return inner_->segments(); }
  void add_costates(const double* x, const double* lambda, Trajectory& tr) const override {
    std::vector<double> l(row_.size());
    for (size_t j = 0; j < row_.size(); ++j) l[j] = lambda[row_[j]];
    inner_->add_costates(in_copy(x).data(), l.data(), tr);
  }
  bool is_defect(int j) const override { return inner_->is_defect(row_inv_[j]); }
  MultiplierPlace constraint_place(int j) const override { return inner_->constraint_place(row_inv_[j]); }
  MultiplierPlace variable_place(int i) const override { return inner_->variable_place(var_inv_[i]); }

 private:
  const double* in(const double* x) {
    inner_->threads = threads;
    for (size_t i = 0; i < var_.size(); ++i) xi_[i] = x[var_[i]];
    return xi_.data();
  }
  std::vector<double> in_copy(const double* x) const {
    std::vector<double> v(var_.size());
    for (size_t i = 0; i < var_.size(); ++i) v[i] = x[var_[i]];
    return v;
  }
  const double* columns_in(const double* c) {
    for (size_t i = 0; i < var_.size(); ++i) ci_[i] = c[var_[i]];
    return ci_.data();
  }
  const double* rows_in(const double* r) {
    for (size_t j = 0; j < row_.size(); ++j) gi_[j] = r[row_[j]];
    return gi_.data();
  }
  std::vector<double> out(const std::vector<double>& v) const {
    std::vector<double> o(v.size());
    for (size_t i = 0; i < v.size(); ++i) o[var_[i]] = v[i];
    return o;
  }

  std::unique_ptr<TranscribedNlp> inner_;
  std::vector<int> var_, row_, var_inv_, row_inv_;
  std::vector<double> xi_, vi_, ci_, gi_;
};

class RenumberedTranscription : public Transcription {
 public:
  RenumberedTranscription(CollocationScheme scheme, bool shuffled)
      : inner_(std::move(scheme)), shuffled_(shuffled) {}
  std::unique_ptr<TranscribedNlp> transcribe(const Problem& problem) const override {
    return std::make_unique<RenumberedNlp>(inner_.transcribe(problem), shuffled_);
  }
  int order() const override { return inner_.order(); }

 private:
  LocalCollocation inner_;
  bool shuffled_;
};

template <class T, class... A>
TranscriptionFactory make(A... a) {
  return [=] { return std::unique_ptr<Transcription>(std::make_unique<T>(a...)); };
}

}  // namespace

LOBATTO_REGISTER_TRANSCRIPTION("trapezoid-exact", "trapezoid, the exact Hessian pattern",
                               make<LocalCollocation>(with_pattern(trapezoid_scheme(), true)));
LOBATTO_REGISTER_TRANSCRIPTION("hermite-simpson-exact",
                               "compressed Hermite-Simpson, the exact Hessian pattern",
                               make<LocalCollocation>(with_pattern(hermite_simpson_scheme(), true)));
LOBATTO_REGISTER_TRANSCRIPTION("hermite-simpson-separated", "separated Hermite-Simpson, dense Hessian blocks",
                               make<LocalCollocation>(separated_form(hermite_simpson_scheme())));
LOBATTO_REGISTER_TRANSCRIPTION("hermite-simpson-separated-exact",
                               "separated Hermite-Simpson, the exact Hessian pattern",
                               make<LocalCollocation>(with_pattern(separated_form(hermite_simpson_scheme()),
                                                                   true)));
LOBATTO_REGISTER_TRANSCRIPTION("gauss-lobatto-7-exact",
                               "compressed Gauss-Lobatto 7, the exact Hessian pattern",
                               make<LocalCollocation>(with_pattern(gauss_lobatto7_scheme(), true)));
LOBATTO_REGISTER_TRANSCRIPTION("gauss-lobatto-7-separated", "separated Gauss-Lobatto 7, dense Hessian blocks",
                               make<LocalCollocation>(separated_form(gauss_lobatto7_scheme())));
LOBATTO_REGISTER_TRANSCRIPTION("gauss-lobatto-7-separated-exact",
                               "separated Gauss-Lobatto 7, the exact Hessian pattern",
                               make<LocalCollocation>(with_pattern(separated_form(gauss_lobatto7_scheme()),
                                                                   true)));
LOBATTO_REGISTER_TRANSCRIPTION("radau-dense", "Radau, dense Hessian blocks", make<RadauWithPattern>(false));
LOBATTO_REGISTER_TRANSCRIPTION("gauss-lobatto-7-reversed",
                               "Gauss-Lobatto 7, variables and rows in reverse order",
                               make<RenumberedTranscription>(gauss_lobatto7_scheme(), false));
LOBATTO_REGISTER_TRANSCRIPTION("gauss-lobatto-7-shuffled", "Gauss-Lobatto 7, variables and rows shuffled",
                               make<RenumberedTranscription>(gauss_lobatto7_scheme(), true));

}  // namespace lobatto
