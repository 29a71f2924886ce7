// `lobatto compare PROBLEM`: the transcriptions side by side over a range of meshes (or along
// mesh refinement): NLP size, iterations, solve time, objective, its error against the
// best-resolved solve, and the re-integration (verification) error. Writes compare.csv,
// compare.md and log-log plots (gnuplot), and says what each transcription needs for a target
// accuracy.
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>

#include "apps/gnuplot.h"
#include "apps/html_report.h"
#include "driver/arguments.h"
#include "driver/output_folder.h"
#include "driver/refine.h"
#include "driver/solution_io.h"
#include "driver/solve.h"
#include "framework/errors.h"
#include "framework/problem_file.h"
#include "transcriptions/collocation_scheme.h"

namespace lobatto {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const char* kCompareUsage = R"(usage: lobatto compare PROBLEM [options]
  --case NAME              a preset of settings defined by the problem
  --set KEY=VALUE          a problem setting (repeatable)
  --transcriptions a,b     transcriptions (default: all, radau at degrees 4 and 8); radau:N
                           is radau with every segment of degree N
  --segments LIST          meshes, ';'-separated, each N or N,M,... per phase (e.g. '20,10;40,30')
  --sweep                  a geometric sweep per transcription (the default; see docs/cli.md)
  --solver NAME            NLP back end (default: ipopt)
  --repeat N               solves per mesh; the time is their median (default: 1)
  --refine TOL             mesh refinement from each transcription's smallest mesh, one row per pass
  --target E               accuracy for the summary (default: 1e-6 relative error in the final a,
                           or in the objective when no state is named a)
  --verify-timeout S       abandon a re-integration after S seconds (default: 60)
  --out DIR                where compare.csv, compare.md and the plots go (default: .)
)";

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> r;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, sep))
    if (!item.empty()) r.push_back(item);
  return r;
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<std::vector<int>> parse_mesh_list(const std::string& s) {
  std::vector<std::vector<int>> r;
  const std::string what =
      "--segments takes meshes separated by ';', each N or N,M,... (positive integers), got '" + s + "'";
  if (s.empty() || s.front() == ';' || s.back() == ';' || s.find(";;") != std::string::npos)
    throw InputError(what);  // an empty mesh is a mistake, not one to leave out
  for (const auto& spec : split(s, ';')) {
    std::vector<int> m;
    for (const auto& item : split(spec, ',')) {
      try {
        size_t used;
        const int v = std::stoi(item, &used);
        if (used != item.size() || v < 1) throw InputError(what);
        m.push_back(v);
      } catch (const std::logic_error&) {
        throw InputError(what);
      }
    }
    if (m.empty()) throw InputError(what);
    r.push_back(m);
  }
  if (r.empty()) throw InputError(what);
  return r;
}

std::string mesh_text(const std::vector<int>& m) {
  std::string r;
  for (int s : m) {
    if (!r.empty()) r += '+';
    r += std::to_string(s);
  }
  return r;
}

int total(const std::vector<int>& m) {
  int t = 0;
  for (int s : m) t += s;
  return t;
}

// Base segment counts of the sweep (first phase; the others keep the problem's default ratio):
// gauss-lobatto-7 {10, 20, 40, 80}, hermite-simpson 4 times as many, trapezoid 15 times. (One
// level more costs the lunar transfer six minutes instead of one, and its finest hermite-simpson
// and trapezoid meshes then converge to other local optima: docs/compare-transcriptions.md.)
std::vector<int> sweep_levels(const std::string& transcription) {
  const std::vector<int> base = {10, 20, 40, 80};
  const int factor = transcription == "gauss-lobatto-7" || transcription.starts_with("radau") ? 1
                     : transcription == "trapezoid"                                           ? 15
                                                                                              : 4;
  std::vector<int> r;
  for (int b : base) r.push_back(b * factor);
  return r;
}

std::string sci(double v, int digits = 2) {
  if (!std::isfinite(v)) return "—";
  char b[32];
  std::snprintf(b, sizeof b, "%.*e", digits, v);
  return b;
}

std::string num(double v, const char* fmt = "%.10g") {
  if (!std::isfinite(v)) return "";
  char b[48];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

struct Row {
  std::string transcription;
  int order = 0, pass = -1;
  std::vector<int> segments;
  int variables = 0, constraints = 0, jacobian_nonzeros = 0, iterations = 0;
  std::string status;
  bool converged = false;
  double median_s = kNaN, min_s = kNaN, max_s = kNaN, objective = kNaN, objective_error = kNaN;
  std::vector<double> final_error, max_error, a_error, segment_error;  // per phase
  bool verified = false, verify_timed_out = false;
  double max_of(const std::vector<double>& v) const {
    double m = kNaN;
    for (double x : v)
      if (std::isfinite(x)) m = std::isfinite(m) ? std::max(m, x) : x;
    return m;
  }
};

void fill_verification(Row& row, const SolveOutcome& o, const std::vector<PhaseVerification>& verification,
                       size_t phases) {
  row.final_error.assign(phases, kNaN);
  row.max_error.assign(phases, kNaN);
  row.a_error.assign(phases, kNaN);
  for (size_t ip = 0; ip < verification.size() && ip < phases; ++ip) {
    const auto& v = verification[ip];
    row.final_error[ip] = *std::max_element(v.final_error.begin(), v.final_error.end());
    row.max_error[ip] = *std::max_element(v.max_error.begin(), v.max_error.end());
    const auto a = std::find(v.states.begin(), v.states.end(), "a");
    if (a != v.states.end() && ip < o.trajectory.phases.size() && !o.trajectory.phases[ip].states.empty()) {
      const size_t k = a - v.states.begin();
      const double af = o.trajectory.phases[ip].states.back()[k];
      row.a_error[ip] = v.final_error[k] / std::max(std::abs(af), 1e-300);
    }
    row.verified = true;
  }
}

void fill_sizes(Row& row, const SolveOutcome& o) {
  row.variables = o.variables;
  row.constraints = o.constraints;
  row.jacobian_nonzeros = o.jacobian_nonzeros;
}

// Least-squares slope of log(err) against log(segments): the observed order (error ~ N^-rate).
double observed_rate(const std::vector<std::pair<double, double>>& pts) {
  std::vector<std::pair<double, double>> p;
  for (auto [n, e] : pts)
    if (n > 0 && e > 0 && std::isfinite(e)) p.push_back({std::log(n), std::log(e)});
  if (p.size() < 2) return kNaN;
  double mx = 0, my = 0;
  for (auto [x, y] : p) mx += x, my += y;
  mx /= p.size(), my /= p.size();
  double sxy = 0, sxx = 0;
  for (auto [x, y] : p) sxy += (x - mx) * (y - my), sxx += (x - mx) * (x - mx);
  return sxx > 0 ? -sxy / sxx : kNaN;
}

// The same between consecutive meshes: "2.3, 2.1, 2.0".
std::string pairwise_rates(std::vector<std::pair<double, double>> pts) {
  std::sort(pts.begin(), pts.end());
  std::string r;
  for (size_t i = 1; i < pts.size(); ++i) {
    const auto [n0, e0] = pts[i - 1];
    const auto [n1, e1] = pts[i];
    if (!(e0 > 0 && e1 > 0 && std::isfinite(e0) && std::isfinite(e1) && n1 > n0)) continue;
    char b[32];
    std::snprintf(b, sizeof b, "%s%.1f", r.empty() ? "" : ", ", -std::log(e1 / e0) / std::log(n1 / n0));
    r += b;
  }
  return r;
}

// verify() in a child process, abandoned after `limit` seconds: re-integrating a solution that
// is far from resolved (a coarse mesh's spurious optimum) can take the adaptive integrator
// practically forever. The child sends max_error then final_error of each phase as doubles.
std::optional<std::vector<PhaseVerification>> verify_within(const Problem& problem, const Trajectory& t,
                                                            double limit) {
  std::fflush(nullptr);
  int fds[2];
  if (pipe(fds) != 0) return verify(problem, t);
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return verify(problem, t);
  }
  if (pid == 0) {
    close(fds[0]);
    std::vector<double> out;
    for (const auto& v : verify(problem, t)) {
      out.insert(out.end(), v.max_error.begin(), v.max_error.end());
      out.insert(out.end(), v.final_error.begin(), v.final_error.end());
    }
    const char* p = reinterpret_cast<const char*>(out.data());
    size_t left = out.size() * sizeof(double);
    while (left > 0) {
      const ssize_t w = write(fds[1], p, left);
      if (w <= 0) _exit(1);
      p += w, left -= w;
    }
    _exit(0);
  }
  close(fds[1]);
  std::string bytes;
  const auto deadline = Clock::now() + std::chrono::duration<double>(limit);
  bool done = false, timed_out = false;
  while (!done) {
    const double remaining = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (remaining <= 0) {
      timed_out = true;
      break;
    }
    pollfd pfd{fds[0], POLLIN, 0};
    const int r = poll(&pfd, 1, static_cast<int>(std::min(remaining * 1000, 1e9)) + 1);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) continue;
    char buf[65536];
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n > 0)
      bytes.append(buf, n);
    else
      done = true;  // end of file (or error): the child is finished
  }
  close(fds[0]);
  if (timed_out) kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  if (timed_out) return std::nullopt;
  size_t need = 0;
  for (int ip = 0; ip < problem.num_phases(); ++ip) need += 2 * problem.phase(ip).num_states();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || bytes.size() != need * sizeof(double))
    return verify(problem, t);  // the child failed oddly: do it here
  std::vector<double> v(need);
  std::memcpy(v.data(), bytes.data(), bytes.size());
  std::vector<PhaseVerification> result;
  size_t k = 0;
  for (int ip = 0; ip < problem.num_phases(); ++ip) {
    PhaseVerification pv;
    pv.phase = problem.phase(ip).name();
    pv.states = problem.phase(ip).state_names();
    const size_t nx = pv.states.size();
    pv.max_error.assign(v.begin() + k, v.begin() + k + nx);
    pv.final_error.assign(v.begin() + k + nx, v.begin() + k + 2 * nx);
    k += 2 * nx;
    result.push_back(std::move(pv));
  }
  return result;
}

// A transcription as compare names it: NAME, or NAME:N for one of a degree per segment (radau)
// with every segment of degree N.
struct TranscriptionSpec {
  std::string name;
  int degree = 0;  // 0: the transcription's default
};

TranscriptionSpec parse_transcription(const std::string& text) {
  TranscriptionSpec t;
  const auto colon = text.find(':');
  t.name = text.substr(0, colon);
  const auto transcription = make_transcription(t.name);  // InputError naming the registered ones
  if (colon == std::string::npos) return t;
  if (transcription->default_degree() == 0)
    throw InputError("'" + text + "': " + t.name + " has a fixed degree; NAME:N is for radau");
  t.degree = positive_integer("--transcriptions", text.substr(colon + 1));
  if (t.degree > kMaxRadauDegree)
    throw InputError("'" + text + "': a degree is 1 to " + std::to_string(kMaxRadauDegree));
  return t;
}

void apply_transcription(SolveRequest& r, const std::string& text) {
  const TranscriptionSpec t = parse_transcription(text);
  r.transcription = t.name;
  r.degrees = t.degree > 0 ? std::vector<int>{t.degree} : std::vector<int>{};
}

int order_of(const std::string& text) {
  const TranscriptionSpec t = parse_transcription(text);
  return t.degree > 0 ? 2 * t.degree - 1 : make_transcription(t.name)->order();
}

// A Markdown table: the header, its rule, one line per row.
std::string markdown_table(const std::vector<std::string>& header,
                           const std::vector<std::vector<std::string>>& rows) {
  std::string r = "|";
  for (const auto& h : header) r += " " + h + " |";
  r += "\n|";
  for (size_t k = 0; k < header.size(); ++k) r += "---|";
  r += "\n";
  for (const auto& row : rows) {
    r += "|";
    for (const auto& c : row) r += " " + c + " |";
    r += "\n";
  }
  return r;
}

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};

}  // namespace

int run_compare(const std::vector<std::string>& args) {
  SolveRequest base;
  std::vector<std::string> transcriptions;
  std::vector<std::vector<int>> meshes;
  bool sweep = false;
  int repeat = 1;
  double refine = 0, target = 1e-6, verify_limit = 60;
  std::string out = ".";
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw InputError(a + " needs a value");
      return args[++i];
    };
    if (a == "--case")
      base.case_name = value();
    else if (a == "--set")
      base.settings.push_back(key_value(a, value()));
    else if (a == "--transcriptions")
      transcriptions = split(value(), ',');
    else if (a == "--segments")
      meshes = parse_mesh_list(value());
    else if (a == "--sweep")
      sweep = true;
    else if (a == "--solver")
      base.solver = value();
    else if (a == "--repeat")
      repeat = positive_integer(a, value());
    else if (a == "--refine")
      refine = positive_number(a, value());
    else if (a == "--target")
      target = positive_number(a, value());
    else if (a == "--verify-timeout")
      verify_limit = positive_number(a, value());
    else if (a == "--out")
      out = value();
    else if (a == "--help") {
      std::fputs(kCompareUsage, stdout);
      return 0;
    } else if (!a.empty() && a[0] == '-')
      throw InputError("unknown option '" + a + "' for compare; see 'lobatto compare --help'");
    else if (base.problem.empty())
      base.problem = a;
    else
      throw InputError("compare takes one problem, got '" + base.problem + "' and '" + a + "'");
  }
  if (base.problem.empty()) throw InputError("compare needs a problem name; 'lobatto list' shows them");
  if (sweep && !meshes.empty()) throw InputError("--segments and --sweep exclude each other");
  base.problem = resolve_problem(base.problem);
  find_problem(base.problem);
  if (transcriptions.empty())
    for (const auto* e : transcription_registry().list()) {
      if (make_transcription(e->name)->default_degree() > 0) {
        transcriptions.push_back(e->name + ":4");
        transcriptions.push_back(e->name + ":8");
      } else {
        transcriptions.push_back(e->name);
      }
    }
  base.solver_options.quiet = true;
  base.verify = true;
  gnuplot::require();

  // The meshes of each transcription, every request validated before anything is solved.
  struct Job {
    std::string transcription;
    std::vector<int> segments;
  };
  std::vector<Job> jobs;
  int phases = 0;
  std::vector<std::string> phase_names;
  for (const auto& t : transcriptions) {
    SolveRequest r = base;
    apply_transcription(r, t);
    const Problem dflt = build_problem(r);
    phases = dflt.num_phases();
    phase_names.clear();
    for (int ip = 0; ip < phases; ++ip) phase_names.push_back(dflt.phase(ip).name());
    std::vector<std::vector<int>> ms = meshes;
    if (ms.empty())
      for (int level : sweep_levels(t)) {
        std::vector<int> m;
        for (int ip = 0; ip < phases; ++ip)
          m.push_back(std::max(1, static_cast<int>(std::lround(level * double(dflt.phase(ip).num_segments()) /
                                                               dflt.phase(0).num_segments()))));
        ms.push_back(m);
      }
    if (refine > 0) {  // only the smallest mesh: refinement takes it from there
      auto smallest =
          std::min_element(ms.begin(), ms.end(), [](auto& x, auto& y) { return total(x) < total(y); });
      ms = {*smallest};
    }
    for (const auto& m : ms) {
      r.segments = m;
      validate(r);
      jobs.push_back({t, m});
    }
  }
  bool has_a = false;
  {
    const Problem p = build_problem(base);
    for (int ip = 0; ip < p.num_phases(); ++ip)
      for (const auto& n : p.phase(ip).state_names()) has_a = has_a || n == "a";
  }

  check_output_folder(out);  // last of the checks: a refused command creates no folder

  std::vector<Row> rows;
  const auto started = Clock::now();
  if (refine <= 0) {
    const int n = static_cast<int>(jobs.size()) * repeat;
    int k = 0;
    std::map<std::string, double> seconds_per_segment;  // wall time per segment, by transcription
    double overall_rate = 0;
    for (size_t j = 0; j < jobs.size(); ++j) {
      const auto& job = jobs[j];
      SolveRequest r = base;
      apply_transcription(r, job.transcription);
      r.segments = job.segments;
      Row row;
      row.transcription = job.transcription;
      row.order = order_of(job.transcription);
      row.segments = job.segments;
      std::vector<double> times;
      r.verify = false;  // verified below, within the time limit
      for (int rep = 0; rep < repeat; ++rep) {
        const auto t0 = Clock::now();
        const SolveOutcome o = solve(r);
        std::optional<std::vector<PhaseVerification>> verification;
        if (rep == repeat - 1) verification = verify_within(o.problem, o.trajectory, verify_limit);
        const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
        times.push_back(o.result.wall_seconds);
        seconds_per_segment[job.transcription] = wall / total(job.segments);
        overall_rate = overall_rate == 0 ? wall / total(job.segments)
                                         : std::max(overall_rate, wall / total(job.segments));
        if (rep == repeat - 1) {
          fill_sizes(row, o);
          row.segments = o.segments;
          row.iterations = o.result.iterations;
          row.status = to_string(o.result.status);
          row.converged = o.converged();
          row.objective = o.objective;
          fill_verification(row, o, verification ? *verification : std::vector<PhaseVerification>{}, phases);
          row.verify_timed_out = !verification;
        }
        ++k;
        double left = 0;
        for (size_t jj = j; jj < jobs.size(); ++jj) {
          const int reps = jj == j ? repeat - rep - 1 : repeat;
          auto it = seconds_per_segment.find(jobs[jj].transcription);
          left +=
              reps * total(jobs[jj].segments) * (it != seconds_per_segment.end() ? it->second : overall_rate);
        }
        std::fprintf(stderr, "%d/%d %s %s %s %.2f s%s, ~%.0f s left\n", k, n, job.transcription.c_str(),
                     mesh_text(o.segments).c_str(), to_string(o.result.status).c_str(), o.result.wall_seconds,
                     rep == repeat - 1 && !verification ? " (verification timed out)" : "", left);
      }
      row.median_s = median(times);
      row.min_s = *std::min_element(times.begin(), times.end());
      row.max_s = *std::max_element(times.begin(), times.end());
      rows.push_back(row);
    }
  } else {
    RefineOptions ro;
    ro.tolerance = refine;
    for (size_t j = 0; j < jobs.size(); ++j) {
      const auto& job = jobs[j];
      SolveRequest r = base;
      apply_transcription(r, job.transcription);
      r.segments = job.segments;
      r.verify = false;  // the last pass is verified below, within the time limit
      const int order = order_of(job.transcription);
      const RefineResult res = solve_refined(r, ro, [&](const RefinePass& p) {
        double e = 0;
        for (double x : p.max_error) e = std::max(e, x);
        std::fprintf(stderr, "%zu/%zu %s pass %d %s %s %.2f s, max segment error %.1e (%.0f s so far)\n",
                     j + 1, jobs.size(), job.transcription.c_str(), p.pass, mesh_text(p.segments).c_str(),
                     to_string(p.status).c_str(), p.seconds, e,
                     std::chrono::duration<double>(Clock::now() - started).count());
      });
      const auto verification = verify_within(res.outcome.problem, res.outcome.trajectory, verify_limit);
      for (size_t ip = 0; ip < res.passes.size(); ++ip) {
        const auto& p = res.passes[ip];
        Row row;
        row.transcription = job.transcription;
        row.order = order;
        row.pass = p.pass;
        row.segments = p.segments;
        row.iterations = p.iterations;
        row.status = to_string(p.status);
        row.converged = p.status == SolveStatus::optimal;
        row.median_s = row.min_s = row.max_s = p.seconds;
        row.objective = p.objective;
        row.segment_error = p.max_error;
        if (ip + 1 == res.passes.size()) {
          fill_sizes(row, res.outcome);
          fill_verification(row, res.outcome, verification ? *verification : std::vector<PhaseVerification>{},
                            phases);
          row.verify_timed_out = !verification;
        } else {  // the NLP's size depends only on the segment counts
          SolveRequest s = r;
          s.segments = p.segments;
          s.mesh = p.mesh;
          s.mesh_degrees = p.degrees;
          const Problem pr = build_problem(s);
          auto nlp = make_transcription(s.transcription)->transcribe(pr);
          row.variables = nlp->num_variables();
          row.constraints = nlp->num_constraints();
          row.jacobian_nonzeros = nlp->jacobian_nonzeros();
          row.final_error.assign(phases, kNaN);
          row.max_error.assign(phases, kNaN);
          row.a_error.assign(phases, kNaN);
        }
        rows.push_back(row);
      }
    }
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();

  // The reference: the largest converged NLP of the highest-order transcription that has one.
  const Row* ref = nullptr;
  for (const auto& row : rows)
    if (row.converged &&
        (!ref || row.order > ref->order || (row.order == ref->order && row.variables > ref->variables)))
      ref = &row;
  if (ref)
    for (auto& row : rows)
      if (row.converged) {
        const double scale = std::abs(ref->objective) > 0 ? std::abs(ref->objective) : 1.0;
        row.objective_error = std::abs(row.objective - ref->objective) / scale;
      }
  // The accuracy measure of the summary and the rates.
  auto accuracy = [&](const Row& row) { return has_a ? row.max_of(row.a_error) : row.objective_error; };
  const std::string accuracy_name =
      has_a ? "relative error in the final a (re-integration)" : "relative error in the objective";

  // Tables.
  std::ostringstream csv, md;
  csv << "transcription,order," << (refine > 0 ? "pass," : "")
      << "segments,total_segments,variables,constraints,jacobian_nonzeros,iterations,status,median_s,min_s,"
         "max_s,"
         "objective,objective_error";
  for (const auto& p : phase_names) {
    csv << "," << p << "_final_error," << p << "_max_error";
    if (has_a) csv << "," << p << "_a_final_relative_error";
    if (refine > 0) csv << "," << p << "_segment_error";
  }
  csv << ",max_final_error,max_error" << (has_a ? ",a_final_relative_error" : "") << "\n";
  std::string command = "lobatto compare";
  for (const auto& a : args)
    command += " " + (a.find_first_of(" ;") == std::string::npos ? a : "'" + a + "'");
  md << "`" << command << "`\n\n";
  std::ostringstream intro;  // the table's explanation, in compare.md and report.html
  intro
      << "Problem " << base.problem << (base.case_name.empty() ? "" : ", case " + base.case_name)
      << ", solver " << base.solver << "; " << rows.size() << " rows in " << num(elapsed, "%.0f") << " s"
      << (refine > 0 ? "; mesh refinement to " + sci(refine, 1) + " per segment"
                     : "; times are medians over " + std::to_string(repeat) + " solve(s)")
      << ". Objective error: relative to the reference row (**ref**: the largest converged NLP of the "
         "highest-order transcription). Re-integration: the largest state error at the phase end / over the "
         "phase, per phase"
      << (has_a ? "; final a: relative error in the final semimajor axis, per phase" : "") << ".";
  md << intro.str() << "\n\n";
  // The table's cells once, for compare.md and report.html.
  std::vector<std::string> header = {"transcription"};
  if (refine > 0) header.push_back("pass");
  header.insert(header.end(), {"segments", "NLP vars", "cons", "jac nnz", "iter", "status", "solve s",
                               "objective", "obj. error", "re-int. end / max"});
  if (has_a) header.push_back("final a rel.");
  if (refine > 0) header.push_back("segment error");
  std::vector<std::vector<std::string>> cells;
  for (const auto& row : rows) {
    csv << row.transcription << "," << row.order << "," << (refine > 0 ? std::to_string(row.pass) + "," : "")
        << mesh_text(row.segments) << "," << total(row.segments) << "," << row.variables << ","
        << row.constraints << "," << row.jacobian_nonzeros << "," << row.iterations << "," << row.status
        << "," << num(row.median_s, "%.4f") << "," << num(row.min_s, "%.4f") << "," << num(row.max_s, "%.4f")
        << "," << num(row.objective) << "," << num(row.objective_error, "%.3e");
    std::string verif, aerr, serr;
    for (int ip = 0; ip < phases; ++ip) {
      csv << "," << num(row.final_error[ip], "%.3e") << "," << num(row.max_error[ip], "%.3e");
      if (has_a) csv << "," << num(row.a_error[ip], "%.3e");
      if (refine > 0)
        csv << "," << num(ip < (int)row.segment_error.size() ? row.segment_error[ip] : kNaN, "%.3e");
      verif += (ip ? "; " : "") + sci(row.final_error[ip], 1) + " / " + sci(row.max_error[ip], 1);
      aerr += (ip ? " / " : "") + sci(row.a_error[ip], 1);
      serr += (ip ? " / " : "") + sci(ip < (int)row.segment_error.size() ? row.segment_error[ip] : kNaN, 1);
    }
    csv << "," << num(row.max_of(row.final_error), "%.3e") << "," << num(row.max_of(row.max_error), "%.3e");
    if (has_a) csv << "," << num(row.max_of(row.a_error), "%.3e");
    csv << "\n";
    std::vector<std::string> c = {row.transcription};
    if (refine > 0) c.push_back(std::to_string(row.pass));
    const std::string unverified = row.verify_timed_out ? "timed out" : "—";
    c.insert(c.end(),
             {mesh_text(row.segments), std::to_string(row.variables), std::to_string(row.constraints),
              std::to_string(row.jacobian_nonzeros), std::to_string(row.iterations), row.status,
              num(row.median_s, "%.3f"), num(row.objective, "%.9g"),
              &row == ref ? std::string("**ref**") : sci(row.objective_error, 1),
              row.verified ? verif : unverified});
    if (has_a) c.push_back(row.verified ? aerr : unverified);
    if (refine > 0) c.push_back(serr);
    cells.push_back(std::move(c));
  }
  md << markdown_table(header, cells);

  // Observed rates and what each transcription needs for the target.
  const std::string rates_intro =
      "Observed rates: least-squares slope of log error against log total segments over the converged "
      "rows (error ~ N^-rate), and in brackets the slopes between consecutive meshes; the "
      "transcription's order beside its name:";
  md << "\n" << rates_intro << "\n\n";
  std::vector<std::string> rates_header = {"transcription", "objective error"};
  if (has_a) rates_header.push_back("final a (rel.)");
  rates_header.push_back("max state error over the phases");
  std::vector<std::vector<std::string>> rates;
  std::string summary = "target " + sci(target, 0) + " (" + accuracy_name + "):";
  for (const auto& t : transcriptions) {
    std::vector<std::pair<double, double>> eo, ea, em;
    const Row *smallest = nullptr, *fastest = nullptr;
    double best = kNaN;
    int order = 0;
    for (const auto& row : rows) {
      if (row.transcription != t || !row.converged) continue;
      order = row.order;
      const double n = total(row.segments);
      if (&row != ref) eo.push_back({n, row.objective_error});
      ea.push_back({n, row.max_of(row.a_error)});
      em.push_back({n, row.max_of(row.max_error)});
      const double acc = accuracy(row);
      if (std::isfinite(acc) && !(acc >= best)) best = acc;
      if (std::isfinite(acc) && acc <= target) {
        if (!smallest || row.variables < smallest->variables) smallest = &row;
        if (!fastest || row.median_s < fastest->median_s) fastest = &row;
      }
    }
    auto both = [](const std::vector<std::pair<double, double>>& p) {
      const std::string pw = pairwise_rates(p);
      return num(observed_rate(p), "%.1f") + (pw.empty() ? "" : " (" + pw + ")");
    };
    rates.push_back({t + " (" + std::to_string(order) + ")", both(eo)});
    if (has_a) rates.back().push_back(both(ea));
    rates.back().push_back(both(em));
    char b[256];
    if (smallest)
      std::snprintf(b, sizeof b, " %s needs %d variables (%s), fastest %.2f s (%s);", t.c_str(),
                    smallest->variables, mesh_text(smallest->segments).c_str(), fastest->median_s,
                    mesh_text(fastest->segments).c_str());
    else
      std::snprintf(b, sizeof b, " %s not reached (best %s);", t.c_str(), sci(best, 1).c_str());
    summary += b;
  }
  if (!summary.empty() && summary.back() == ';') summary.back() = '.';
  md << markdown_table(rates_header, rates) << "\n" << summary << "\n";

  // Plots: one line per transcription, converged rows only.
  std::filesystem::create_directories(out);
  std::vector<gnuplot::Figure> figures;
  std::map<std::string, std::string> data;
  std::map<std::pair<long, int>, bool> present;  // (transcription, column) has a plottable value
  for (const auto& t : transcriptions) {
    std::vector<const Row*> rs;
    for (const auto& row : rows)
      if (row.transcription == t && row.converged) rs.push_back(&row);
    std::sort(rs.begin(), rs.end(), [](auto* x, auto* y) { return x->variables < y->variables; });
    std::string block;
    auto positive = [&](int col, double v) {
      if (!(std::isfinite(v) && v > 0)) return std::string("NaN");
      present[{&t - transcriptions.data(), col}] = true;
      return num(v, "%.6e");
    };
    for (const auto* row : rs)
      block += std::to_string(row->variables) + " " + num(row->median_s, "%.6f") + " " +
               std::to_string(total(row->segments)) + " " + num(row->objective, "%.12g") + " " +
               positive(5, row->objective_error) + " " + positive(6, row->max_of(row->max_error)) + " " +
               positive(7, row->max_of(row->a_error)) + " " + positive(8, row->max_of(row->segment_error)) +
               "\n";
    if (!block.empty()) present[{&t - transcriptions.data(), 4}] = true;
    if (!block.empty()) data["d_" + std::to_string(&t - transcriptions.data())] = block;
  }
  const std::string title = "lobatto compare " + base.problem +
                            (base.case_name.empty() ? "" : ", case " + base.case_name) +
                            (refine > 0 ? ", mesh refinement to " + sci(refine, 0) : "");
  auto lines = [&](std::vector<std::pair<int, std::string>> columns, const std::string& xcol) {
    std::vector<gnuplot::Line> ls;
    for (size_t i = 0; i < transcriptions.size(); ++i) {
      const std::string b = "d_" + std::to_string(i);
      if (!data.count(b)) continue;
      const std::string colour = kColours[i % 6];
      int dash = 1;
      for (const auto& [col, what] : columns) {
        // A column with no plottable value would make gnuplot fail: leave it out.
        const bool any = present.count({static_cast<long>(i), col}) > 0;
        if (any)
          ls.push_back({b, xcol + ":" + std::to_string(col),
                        transcriptions[i] + (what.empty() ? "" : ": " + what),
                        "linespoints lw 2 pt " + std::to_string(5 + 2 * (int)i) + " ps 1.3 dt " +
                            std::to_string(dash) + " lc rgb '" + colour + "'"});
        ++dash;
      }
    }
    return ls;
  };
  // One kind of error per axis: the verification figures get a panel per kind.
  struct ErrorKind {
    int column;
    std::string title, label;
  };
  std::vector<ErrorKind> verif_kinds = {
      {6, "largest state error over the phases", "absolute state error (each phase's units)"}};
  if (has_a) verif_kinds.push_back({7, "error in the final a, worst phase", "relative error in the final a"});
  if (refine > 0)
    verif_kinds.push_back({8, "largest segment error (the refinement's estimate)", "segment error"});
  auto panel = [&](const std::string& sub, const std::string& xl, const std::string& yl, bool logx, bool logy,
                   std::vector<gnuplot::Line> ls) {
    gnuplot::Panel p;
    p.title = sub;
    p.xlabel = xl;
    p.ylabel = yl;
    p.logx = logx;
    p.logy = logy;
    p.lines = std::move(ls);
    p.key = "below box";  // outside the plot area: never over a curve
    if (!logy && ref) {   // the reference objective
      char b[160];
      std::snprintf(
          b, sizeof b,
          "set arrow from graph 0, first %.12g to graph 1, first %.12g nohead dt 3 lc rgb '#555555'",
          ref->objective, ref->objective);
      p.extra.push_back(b);
      std::snprintf(b, sizeof b,
                    "set label 'reference %.9g' at graph 0.02, first %.12g offset 0,0.7 tc rgb '#555555'",
                    ref->objective, ref->objective);
      p.extra.push_back(b);
    }
    return p;
  };
  auto figure = [&](const std::string& name, std::vector<gnuplot::Panel> panels) {
    std::erase_if(panels, [](const gnuplot::Panel& p) { return p.lines.empty(); });
    if (panels.empty()) return;
    gnuplot::Figure f;
    f.name = name;
    f.title = title;
    f.data = data;
    f.cols = static_cast<int>(panels.size());
    f.width = std::max(1280, 640 * f.cols);
    f.height = 800;
    f.panels = std::move(panels);
    figures.push_back(f);
  };
  auto verification = [&](const std::string& against, const std::string& xl, const std::string& xcol) {
    std::vector<gnuplot::Panel> ps;
    for (const auto& k : verif_kinds)
      ps.push_back(
          panel(k.title + " against " + against, xl, k.label, true, true, lines({{k.column, ""}}, xcol)));
    return ps;
  };
  figure("verification-vs-variables", verification("NLP size", "NLP variables", "1"));
  figure("verification-vs-time", verification("solve time", "solve time, s (median)", "2"));
  figure("objective-vs-segments", {panel("objective against mesh size", "segments (total over the phases)",
                                         "objective", true, false, lines({{4, ""}}, "3"))});
  figure("objective-error-vs-segments",
         {panel("objective error against mesh size (the reference row is left out)",
                "segments (total over the phases)", "relative objective error against the reference", true,
                true, lines({{5, ""}}, "3"))});
  // The tables and figures as one set under the folder's lock, compare.files.json last.
  OutputSet set(out, "compare.files.json", "lobatto compare");
  std::vector<std::string> files;
  try {
    for (const auto& f : figures) {
      auto w = gnuplot::render(f, out);
      for (const auto& file : w) set.add_written(std::filesystem::path(file).filename().string());
      files.insert(files.end(), w.begin(), w.end());
    }
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "lobatto: %s\n", e.what());
  }
  md << "\nPlots:";
  for (const auto& f : figures) md << " [" << f.name << "](" << f.name << ".png)";
  md << "\n";
  set.add("compare.csv", csv.str());
  set.add("compare.md", md.str());
  // The same tables and the figures as one page (the "**ref**" of Markdown as plain text).
  for (auto& c : cells)
    for (auto& cell : c)
      if (cell == "**ref**") cell = "ref";
  std::string page =
      "<nav><a href=\"#results\">results</a><a href=\"#rates\">rates</a><a "
      "href=\"#figures\">figures</a></nav>\n";
  std::string intro_text = intro.str();
  for (auto k = intro_text.find("**ref**"); k != std::string::npos; k = intro_text.find("**ref**"))
    intro_text.replace(k, 7, "ref");
  page += html::section("results", "Results", html::paragraph(intro_text) + html::table(header, cells));
  page += html::section(
      "rates", "Observed rates",
      html::paragraph(rates_intro) + html::table(rates_header, rates) + html::paragraph(summary));
  std::string svgs;
  for (const auto& f : files)
    if (f.ends_with(".svg"))
      svgs += html::svg_figure(html::read_file(f), std::filesystem::path(f).filename().string());
  page += html::section("figures", "Figures", svgs.empty() ? html::paragraph("No figures were made.") : svgs);
  set.add("report.html", html::page(title, command, page));
  set.commit();
  std::fputs(md.str().c_str(), stdout);
  std::printf(
      "written        %s/compare.csv\nwritten        %s/compare.md\nwritten        %s/report.html\nwritten   "
      "     "
      "%s/compare.files.json\n",
      out.c_str(), out.c_str(), out.c_str(), out.c_str());
  for (const auto& f : files) std::printf("written        %s\n", f.c_str());
  return 0;
}

}  // namespace lobatto
