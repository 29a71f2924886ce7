#include "apps/sweep_report.h"

#include <map>

#include "apps/html_report.h"
#include "driver/output_folder.h"

namespace lobatto {

std::string write_sweep_report(const SweepPlan& plan, const SweepLedger& ledger, bool interrupted) {
  // From the CSV just written rather than the records: the page shows what the ledger holds.
  const auto csv = html::parse_csv(html::read_file(plan.out + "/sweep.csv"));
  std::vector<std::vector<std::string>> rows(csv.empty() ? csv.begin() : csv.begin() + 1, csv.end());
  const std::vector<std::string> header = csv.empty() ? std::vector<std::string>{} : csv.front();
  std::map<std::string, int> statuses;
  size_t status_column = header.size();
  for (size_t k = 0; k < header.size(); ++k)
    if (header[k] == "status") status_column = k;
  for (const auto& r : rows)
    if (status_column < r.size()) ++statuses[r[status_column]];

  const size_t done = ledger.done(), failed = ledger.failed();
  std::vector<std::pair<std::string, std::string>> counts = {
      {"points", std::to_string(ledger.total())},
      {"converged", std::to_string(done - failed)},
      {"not converged", std::to_string(failed)},
      {"not done", std::to_string(ledger.total() - done) + (interrupted ? " (interrupted)" : "")}};
  for (const auto& [s, n] : statuses) counts.push_back({"rows with status " + s, std::to_string(n)});
  std::string keys;
  for (const auto& k : plan.keys()) keys += (keys.empty() ? "" : ", ") + k;

  std::string body =
      "<nav><a href=\"#counts\">counts</a><a href=\"#points\">points</a><a "
      "href=\"#identity\">identity</a></nav>\n";
  body += html::section("counts", "Counts", html::key_values(counts));
  body += html::section("points", "Points",
                        html::paragraph("sweep.csv, one row per point with a record; each point's "
                                        "solution.json and result.json are in points/<id>/.") +
                            html::table(header, rows));
  body += html::section("identity", "Identity",
                        html::details("sweep.json: what every point shares",
                                      "<pre>" + html::escape(plan.identity().dump(2)) + "</pre>\n"));
  const std::string title = "lobatto sweep " + plan.base.problem +
                            (plan.base.case_name.empty() ? "" : ", case " + plan.base.case_name);
  const std::string path = plan.out + "/report.html";
  write_file_atomically(path, html::page(title, "grid over " + keys + " — " + plan.out, body));
  return path;
}

}  // namespace lobatto
