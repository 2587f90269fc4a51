#include "src/experiments/run_folder.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "src/io/csv.h"
#include "src/io/output_folder.h"

namespace taskff {

namespace {

// A column of heldout.csv as numbers ("inf" for a diverged task).
std::vector<double> HeldoutColumn(const CsvTable& t, const std::string& name,
                                  const std::string& what) {
  const std::size_t c = t.Column(name, what);
  std::vector<double> v;
  for (std::size_t k = 0; k < t.rows.size(); ++k)
    v.push_back(CsvNumber(t.rows[k][c], what + ": row " + std::to_string(k + 1) + ", " + name));
  return v;
}

// Every checkpoint's ‖Y‖ per held-out task from heldout.csv, checked against summary.json's
// means: the U = 0 column is the one of the checkpoint's plant (the epoch whose mean it
// reports), and the checkpoint's own column must give its mean.
void ReadHeldoutNorms(const std::string& dir, const std::string& text,
                      std::vector<Checkpoint>* checkpoints) {
  const std::string what = "'" + dir + "/heldout.csv'";
  const CsvTable t = ParseCsv(text, what);
  std::vector<std::vector<double>> zero;
  for (const std::string& name : t.header)
    if (name.rfind("norm_y0", 0) == 0) zero.push_back(HeldoutColumn(t, name, what));
  const auto same = [](double a, double b) {
    return a == b || std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b));
  };
  for (Checkpoint& cp : *checkpoints) {
    cp.norm_y = HeldoutColumn(t, "norm_y_k" + std::to_string(cp.tasks), what);
    cp.norm_y0.clear();
    for (const std::vector<double>& z : zero)
      if (same(Mean(z), cp.mean_y0)) cp.norm_y0 = z;
    if (cp.norm_y0.empty() || !same(Mean(cp.norm_y), cp.mean_y)) {
      throw std::invalid_argument(what +
                                  " does not hold the held-out means summary.json gives at " +
                                  std::to_string(cp.tasks) + " tasks");
    }
  }
  Checkpoint& last = checkpoints->back();
  for (std::size_t j = 2; j <= last.refinement.size(); ++j)
    last.refined_norm_y.push_back(HeldoutColumn(t, "norm_y_refined" + std::to_string(j), what));
}

RunResult ReadRunFolder(const std::string& dir) {
  const OutputMarker marker = ReadOutputMarker(dir, OutputKind::kRun);
  auto read = [&](const std::string& name) {
    return ParseJson(ReadSealedFile(dir, name, marker), "'" + dir + "/" + name + "'");
  };  // throws Json::exception for a wrong shape below
  RunResult r;
  r.summary = read("summary.json");
  r.timing = read("timing.json");
  for (const Json& c : r.summary.at("heldout").at("checkpoints")) {
    const std::vector<double> v =
        NormsFromJson(Json::array({c.at("mean_norm_y0"), c.at("mean_norm_y"), c.at("reduction")}));
    r.checkpoints.push_back(Checkpoint{IntegerAs<int>(c.at("tasks"), "tasks"),
                                       v[0],
                                       v[1],
                                       v[2],
                                       IntegerAs<int>(c.at("diverged"), "diverged"),
                                       LearningRuns::FromJson(c.at("plant_runs")),
                                       {}});
  }
  if (r.checkpoints.empty()) throw std::invalid_argument("run folder '" + dir + "': no checkpoint");
  const Json refinement = r.summary.at("heldout").value("refinement", Json::object());
  std::vector<double>& by_runs = r.checkpoints.back().refinement;  // keys "1" … "J"
  by_runs.assign(refinement.size(), NAN);
  for (std::size_t j = 0; j < by_runs.size(); ++j)
    by_runs[j] = NormsFromJson(Json::array({refinement.at(std::to_string(j + 1))}))[0];
  const Json& runs = r.summary.at("plant_runs");
  r.plant_runs = {LearningRuns::FromJson(runs), IntegerAs<long>(runs.at("heldout"), "heldout")};
  ReadHeldoutNorms(dir, ReadSealedFile(dir, "heldout.csv", marker), &r.checkpoints);
  const std::string what = "'" + dir + "/curve.csv'";
  const CsvTable curve = ParseCsv(ReadSealedFile(dir, "curve.csv", marker), what);
  const std::size_t norm_y = curve.Column("norm_y", what);
  for (std::size_t k = 0; k < curve.rows.size(); ++k)  // "inf" for a diverged task
    r.online_norm_y.push_back(
        CsvNumber(curve.rows[k][norm_y], what + ": row " + std::to_string(k + 1)));
  if (r.online_norm_y.size() !=
      static_cast<std::size_t>(r.summary.at("online").at("tasks").get<int>())) {
    throw std::invalid_argument(what + " does not hold every task of the run");
  }
  return r;
}

}  // namespace

std::string ReadRunFile(const std::string& dir, const std::string& name) {
  return ReadSealedFile(dir, name, ReadOutputMarker(dir, OutputKind::kRun));
}

RunResult LoadRunResult(const std::string& dir) {
  try {
    return ReadRunFolder(dir);
  } catch (const Json::exception& e) {  // a file of the wrong shape: bad input, named
    throw std::invalid_argument("run folder '" + dir +
                                "': summary.json or timing.json is damaged (" + e.what() + ")");
  }
}

bool RunHas(const std::string& dir, const std::string& name) {
  try {
    ReadRunFile(dir, name);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

Trajectory ReadRunMotion(const std::string& dir, const std::string& name) {
  return ParseTrajectoryCsv(ReadRunFile(dir, name), "'" + dir + "/" + name + "'");
}

}  // namespace taskff
