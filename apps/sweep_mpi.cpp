#include "apps/sweep_mpi.h"

#include <cstdlib>

#include "framework/errors.h"

#ifdef LOBATTO_WITH_MPI
#include <mpi.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <map>
#include <optional>

#include "apps/sweep_ledger.h"
#include "apps/sweep_local.h"
#include "apps/sweep_point.h"
#include "apps/sweep_progress.h"
#include "apps/sweep_signals.h"
#endif

namespace lobatto {

bool launched_by_mpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
}

#ifndef LOBATTO_WITH_MPI

int run_sweep_mpi(const SweepPlan&, int, bool) {
  throw InputError(
      "launched by mpirun or srun (OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK is set), but this lobatto was "
      "built "
      "without MPI: install libopenmpi-dev and rebuild (LOBATTO_WITH_MPI), or run the sweep without mpirun");
}

#else

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kTagResult = 1;      // worker -> rank 0: the record of its last point ("" at first)
constexpr int kTagAssignment = 2;  // rank 0 -> worker: {"index", "id", "neighbour"} or {"stop"}

// Every MPI call goes to its PMPI_ name: Debian's sequential MUMPS (under Ipopt, loaded before
// libmpi) exports dummy MPI_Init, MPI_Comm_rank, MPI_Finalize and MPI_Wtime, which would
// otherwise shadow the real ones. The profiling names exist in every MPI and nowhere else.
class MpiSession {
 public:
  MpiSession() {
    // The point processes are fork()ed from the ranks; they never call MPI and only _exit().
    setenv("OMPI_MCA_mpi_warn_on_fork", "0", 0);
    PMPI_Init(nullptr, nullptr);
  }
  ~MpiSession() { PMPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

void send_text(int destination, int tag, const std::string& text) {
  PMPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, destination, tag, MPI_COMM_WORLD);
}

std::string receive_text(const MPI_Status& probed, int tag) {
  int n = 0;
  PMPI_Get_count(&probed, MPI_CHAR, &n);
  std::string text(static_cast<size_t>(n), '\0');
  PMPI_Recv(text.data(), n, MPI_CHAR, probed.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return text;
}

[[noreturn]] void abort_job(const std::exception& e) {
  std::fprintf(stderr, "lobatto sweep: %s; aborting the MPI job\n", e.what());
  PMPI_Abort(MPI_COMM_WORLD, 3);
  std::abort();
}

int coordinate(const SweepPlan& plan, int workers) {
  std::optional<SweepLedger> ledger;
  std::string refusal;
  try {
    ledger.emplace(plan);
  } catch (const InputError& e) {
    refusal = e.what();
  }
  int go = refusal.empty();
  PMPI_Bcast(&go, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!go) throw InputError(refusal);
  try {
    report_skipped(plan, *ledger);
    SweepSignals
        signals;  // Ctrl-C reaching rank 0: no new points (mpirun itself ends the job on its own Ctrl-C)
    SweepProgress progress(ledger->total(), ledger->done());
    std::vector<size_t> waiting = ledger->todo();
    const size_t first_wave = std::min(waiting.size(), static_cast<size_t>(workers));
    std::map<int, size_t> assigned;  // worker rank -> point
    int active = workers;
    bool shown = false;
    while (active > 0) {
      int arrived = 0;
      MPI_Status probed;
      // MPI_Iprobe and a short sleep, not a blocking receive: Open MPI's blocking calls spin,
      // and rank 0 would take a core from a solving worker.
      PMPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &arrived, &probed);
      if (!arrived) {
        signals.wait(5);
        continue;
      }
      const int from = probed.MPI_SOURCE;
      const std::string text = receive_text(probed, kTagResult);
      if (!text.empty()) {
        const size_t i = assigned.at(from);
        assigned.erase(from);
        auto record = parse_record(text);
        if (!record) {
          record = PointRecord{};
          record->id = plan.points[i].id;
          record->settings = plan.points[i].settings;
          record->status = "crashed";
          record->message = "rank " + std::to_string(from) + " sent an unreadable record";
        }
        ledger->record(i, *record);
      }
      if (signals.interrupts() == 0 && !waiting.empty()) {
        std::vector<size_t> busy;
        for (const auto& [rank, point] : assigned) busy.push_back(point);
        const size_t k = ledger->pick(waiting, busy);
        const size_t i = waiting[k];
        waiting.erase(waiting.begin() + static_cast<std::ptrdiff_t>(k));
        const auto neighbour = ledger->neighbour_for(i);
        const nlohmann::json a = {{"index", i},
                                  {"id", plan.points[i].id},
                                  {"sweep", plan.identity_hash()},
                                  {"neighbour", neighbour ? static_cast<long long>(*neighbour) : -1LL}};
        send_text(from, kTagAssignment, a.dump());
        assigned[from] = i;
      } else {
        send_text(from, kTagAssignment, R"({"stop":true})");
        --active;
      }
      if (!text.empty() || (!shown && assigned.size() == first_wave)) {
        progress.update(ledger->done(), ledger->failed(), assigned.size());
        shown = true;
      }
    }
    progress.finish();
    return report_sweep(plan, *ledger, signals.interrupts() > 0);
  } catch (const std::exception& e) {  // the workers wait for rank 0: end the job, not just this rank
    abort_job(e);
  }
}

int work(const SweepPlan& plan) {
  int go = 0;
  PMPI_Bcast(&go, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!go) return 2;  // rank 0 says why
  try {
    send_text(0, kTagResult, "");
    while (true) {
      MPI_Status probed;
      PMPI_Probe(0, kTagAssignment, MPI_COMM_WORLD, &probed);
      const nlohmann::json a = nlohmann::json::parse(receive_text(probed, kTagAssignment));
      if (a.contains("stop")) return 0;
      const size_t i = a.at("index").get<size_t>();
      if (i >= plan.points.size() || plan.points[i].id != a.at("id").get<std::string>())
        throw std::runtime_error(
            "rank 0 and this rank disagree on the grid (were they given the same arguments?)");
      // The whole identity, not only the grid: ranks launched with other solve options (MPMD).
      if (a.value("sweep", std::string()) != plan.identity_hash())
        throw std::runtime_error(
            "rank 0 and this rank disagree on the sweep's options (problem, settings, "
            "transcription, mesh, solver options): were they given the same arguments?");
      const long long n = a.at("neighbour").get<long long>();
      const std::optional<size_t> neighbour =
          n >= 0 && static_cast<size_t>(n) < plan.points.size() ? std::optional<size_t>(n) : std::nullopt;
      const auto started = Clock::now();
      const pid_t pid = start_point(plan, i, neighbour);
      int status = 0;
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      const double seconds = std::chrono::duration<double>(Clock::now() - started).count();
      send_text(0, kTagResult, record_json(finish_point(plan, i, status, seconds, neighbour)).dump());
    }
  } catch (const std::exception& e) {
    abort_job(e);
  }
}

}  // namespace

int run_sweep_mpi(const SweepPlan& plan, int jobs, bool jobs_given) {
  MpiSession session;
  int rank = 0, size = 1;
  PMPI_Comm_rank(MPI_COMM_WORLD, &rank);
  PMPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size == 1) return run_sweep_local(plan, jobs);
  if (jobs_given)
    throw InputError(
        "--jobs is for one machine; under mpirun each worker rank solves one point at a time: start "
        "more ranks (mpirun -np K) instead");
  return rank == 0 ? coordinate(plan, size - 1) : work(plan);
}

#endif

}  // namespace lobatto
