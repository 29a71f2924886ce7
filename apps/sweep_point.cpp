#include "apps/sweep_point.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "apps/sweep_continuation.h"
#include "driver/solution_io.h"
#include "framework/interrupt.h"

namespace lobatto {

namespace {

using Clock = std::chrono::steady_clock;

std::string start_of(const SweepPlan& plan, const std::optional<size_t>& neighbour) {
  return neighbour ? "neighbour:" + plan.points[*neighbour].id : "default";
}

PointRecord blank_record(const SweepPlan& plan, size_t i) {
  PointRecord r;
  r.id = plan.points[i].id;
  r.settings = plan.points[i].settings;
  r.sweep = plan.identity_hash();
  return r;
}

void fill_from(PointRecord& r, const SolveOutcome& o) {
  r.status = to_string(o.result.status);
  r.objective = o.objective;
  r.iterations = o.result.iterations;
  r.message = o.result.message;
  for (const auto& v : o.verification)
    for (double e : v.max_error)
      r.max_verification_error =
          std::isnan(r.max_verification_error) ? e : std::max(r.max_verification_error, e);
  for (const auto& [k, v] : o.summary.items())
    if (v.is_number()) r.summary[k] = v.get<double>();
}

// The child's whole life: never returns, never runs the parent's exit handlers (an MPI rank's
// among them), only _exit()s.
[[noreturn]] void run_child(const SweepPlan& plan, size_t i, const std::optional<size_t>& neighbour,
                            pid_t parent, int attempts) {
  setpgid(0, 0);
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(4);  // the parent died before prctl took effect
  signal(SIGCHLD, SIG_DFL);
  signal(SIGINT, SIG_DFL);
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  const auto started = Clock::now();
  const std::string dir = plan.point_dir(i);
  PointRecord rec = blank_record(plan, i);
  rec.start = "default";
  try {
    std::filesystem::create_directories(dir);
    // The solve's own words (warnings, a crash's last message) go to the point's log.
    const int log = open((dir + "/solve.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log >= 0) {
      dup2(log, 1);
      dup2(log, 2);
      close(log);
    }
    InterruptScope interrupt;  // the parent's forwarded SIGINT stops the solve at its next iteration
    SolveRequest req = plan.request(i);
    req.solver_options.quiet = true;
    // With --refine, each solve is a refinement run from the default mesh; its final pass is
    // the point's outcome (and its mesh goes into solution.json).
    // A warm start's iteration limit (apps/sweep_continuation.h) is Ipopt's max_iter for the first
    // pass, unless the sweep sets max_iter itself.
    auto solve = [&plan](const SolveRequest& request, int iteration_limit) {
      SolveRequest r = request;
      RefineOptions refine = plan.refine;
      bool own_limit = false;
      for (const auto& [k, v] : r.solver_options.values) own_limit = own_limit || k == "max_iter";
      if (iteration_limit > 0 && r.solver == "ipopt" && !own_limit) {
        if (refine.tolerance > 0)
          refine.first_pass_max_iter = iteration_limit;
        else
          r.solver_options.values.push_back({"max_iter", std::to_string(iteration_limit)});
      }
      if (refine.tolerance <= 0) return lobatto::solve(r);
      RefineResult rr = solve_refined(r, refine, [](const RefinePass& p) {
        std::fprintf(stderr, "refine pass %d: segments", p.pass);
        for (int n : p.segments) std::fprintf(stderr, " %d", n);
        std::fprintf(stderr, ", max segment error");
        for (double e : p.max_error) std::fprintf(stderr, " %.2e", e);
        std::fprintf(stderr, ", objective %.10g, %s, %d iterations, %.2f s\n", p.objective,
                     to_string(p.status).c_str(), p.iterations, p.seconds);
      });
      std::fprintf(stderr, "refine: %s after %zu passes\n", rr.met ? "tolerance met" : "tolerance NOT met",
                   rr.passes.size());
      return std::move(rr.outcome);
    };
    std::optional<SolveOutcome> outcome;
    std::string warm_note;
    if (neighbour) {
      const std::string from = plan.points[*neighbour].id;
      bool interrupted = interrupt_requested();
      try {
        ContinuationOutcome c = continue_from(plan, i, *neighbour, solve);
        rec.cold_iterations = c.cold_iterations;
        interrupted = interrupted || c.interrupted;
        if (c.outcome) {
          outcome = std::move(c.outcome);
          rec.start = c.start;
          if (c.solves > 1)
            warm_note = std::to_string(c.solves) + " solves, " + std::to_string(c.iterations) +
                        " iterations in all (" + c.note + ")";
        } else {
          warm_note = "from neighbour " + from + ": " + c.note;
        }
      } catch (const std::exception& e) {
        warm_note = "from neighbour " + from + ": " + e.what();
      }
      // Solved from the default guess unless Ctrl-C ended the warm start; with no outcome at all
      // always, so that the point has a solution to write.
      if (!outcome) {
        req.guess.reset();
        outcome = solve(req, 0);
        rec.start = interrupted ? "neighbour:" + from : "default-after-neighbour";
        if (!interrupted) rec.cold_iterations = first_pass_iterations(*outcome);
      }
    } else {
      outcome = solve(req, 0);
      rec.cold_iterations = first_pass_iterations(*outcome);
    }
    write_solution(*outcome, dir);
    rec.solution = file_checksum(dir + "/solution.json");
    fill_from(rec, *outcome);
    if (!warm_note.empty()) rec.message = warm_note + "; then " + rec.message;
  } catch (const std::bad_alloc& e) {  // out of memory: perhaps only now (other jobs), so tried again
    rec.status = "error";
    rec.message = std::string("out of memory (") + e.what() + ")";
    rec.transient = true;
  } catch (const std::exception& e) {
    rec.status = "error";
    rec.message = e.what();
  }
  rec.attempts = attempts;
  rec.wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();
  int code = 0;
  try {
    write_record(rec, plan.record_path(i));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lobatto sweep: %s\n", e.what());
    code = 3;
  }
  std::fflush(nullptr);
  _exit(code);
}

}  // namespace

pid_t start_point(const SweepPlan& plan, size_t i, const std::optional<size_t>& neighbour) {
  std::error_code ignored;
  // The stale record (crashed, interrupted, a transient failure) counts the attempts so far.
  const auto stale = read_record(plan.record_path(i));
  const int attempts = stale && stale->transient ? stale->attempts + 1 : 1;
  // The point's folder is the sweep's own: whatever stands where its files go (a folder named
  // result.json or solution.json, a file named like the point's folder) is stale and goes.
  namespace fs = std::filesystem;
  if (fs::exists(plan.point_dir(i), ignored) && !fs::is_directory(plan.point_dir(i), ignored))
    fs::remove(plan.point_dir(i), ignored);
  fs::remove_all(plan.record_path(i), ignored);
  if (fs::exists(plan.solution_path(i), ignored) && !fs::is_regular_file(plan.solution_path(i), ignored))
    fs::remove_all(plan.solution_path(i), ignored);
  std::fflush(nullptr);  // the child must not write the parent's buffered output again
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) run_child(plan, i, neighbour, parent, attempts);
  setpgid(pid, pid);  // also here: the parent may forward a signal before the child ran setpgid
  return pid;
}

PointRecord finish_point(const SweepPlan& plan, size_t i, int wait_status, double seconds,
                         const std::optional<size_t>& neighbour) {
  // A complete record of this point is the result, even if the child died after writing it.
  if (auto r = read_record(plan.record_path(i));
      r && r->id == plan.points[i].id && r->settings == plan.points[i].settings)
    return *r;
  PointRecord rec = blank_record(plan, i);
  rec.status = "crashed";
  rec.start = start_of(plan, neighbour);
  rec.wall_seconds = seconds;
  if (WIFSIGNALED(wait_status)) {
    const int sig = WTERMSIG(wait_status);
    rec.message = "killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
  } else if (WIFEXITED(wait_status)) {
    rec.message = "exited with code " + std::to_string(WEXITSTATUS(wait_status)) + " without a result record";
  } else {
    rec.message = "ended without a result record";
  }
  std::filesystem::create_directories(plan.point_dir(i));
  write_record(rec, plan.record_path(i));
  return rec;
}

}  // namespace lobatto
