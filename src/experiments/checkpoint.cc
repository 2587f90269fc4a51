#include "src/experiments/checkpoint.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "src/io/files.h"

namespace taskff {

namespace {

Json RngStateToJson(const Rng::State& st) {
  return Json{{"s", {st.s[0], st.s[1], st.s[2], st.s[3]}},
              {"spare_normal", st.spare_normal},
              {"has_spare", st.has_spare}};
}

Rng::State RngStateFromJson(const Json& j) {
  Rng::State st{};
  for (int i = 0; i < 4; ++i) {
    const Json& word = j.at("s").at(i);  // 64 bits as written: a double would be cast
    if (!word.is_number_unsigned() && !(word.is_number_integer() && word.get<long long>() >= 0))
      throw std::invalid_argument("noise: s[" + std::to_string(i) + "] = " + word.dump() +
                                  ": expected an unsigned 64-bit integer");
    st.s[i] = word.get<std::uint64_t>();
  }
  st.spare_normal = j.at("spare_normal").get<double>();
  st.has_spare = j.at("has_spare").get<bool>();
  return st;
}

}  // namespace

Json CheckpointState::HeldoutToJson(const HeldoutNorms& h) {
  Json j{{"norms", NumbersToJson(h.norms)}, {"diverged", h.diverged}};
  if (h.refined.empty()) return j;  // only with the refinement
  for (const std::vector<double>& r : h.refined) j["refined"].push_back(NumbersToJson(r));
  j["refine_runs"] = h.refine_runs;
  return j;
}

HeldoutNorms CheckpointState::HeldoutFromJson(const Json& j) {
  HeldoutNorms h{NormsFromJson(j.at("norms")), IntegerAs<int>(j.at("diverged"), "diverged"), {}, 0};
  for (const Json& r : j.value("refined", Json::array())) h.refined.push_back(NormsFromJson(r));
  h.refine_runs = IntegerAs<long>(j.value("refine_runs", Json(0)), "refine_runs");
  return h;
}

Json CheckpointState::ToJson() const {
  Json snaps = Json::array();
  for (const HeldoutSnapshot& snapshot : snapshots) {
    Json s = HeldoutToJson(snapshot.heldout);
    s["tasks"] = snapshot.tasks;
    s["runs"] = snapshot.runs.ToJson();
    snaps.push_back(s);
  }
  Json j{{"scene", scene},
         {"scene_file", scene_file},
         {"tasks_done", progress.tasks_done},
         {"probe_runs", progress.probe_runs},
         {"learner", learner},
         {"noise", RngStateToJson(noise)},
         {"online_norm_y", NumbersToJson(progress.online_norm_y)},
         {"outcomes", progress.outcomes},
         {"physics_s", progress.physics_s},
         {"learner_s", progress.learner_s},
         {"zero", HeldoutToJson(zero)},
         {"snapshots", snaps},
         {"inputs", {{"files", input_files}, {"cache", cache_entries}, {"cache_dir", cache_dir}}}};
  for (const HeldoutNorms& h : event_zero)
    j["event_zero"].push_back(HeldoutToJson(h));                        // only with events
  if (progress.model_runs >= 0) j["model_runs"] = progress.model_runs;  // only with a model
  return j;
}

CheckpointState CheckpointState::FromJson(const Json& j) {
  try {
    return FromJsonUnchecked(j);
  } catch (const Json::exception& e) {  // a wrong type or a missing key: a crafted file
    throw std::invalid_argument(std::string("the checkpoint is malformed: ") + e.what());
  }
}

void CheckpointState::CheckInputs(const std::map<std::string, std::string>& now,
                                  const std::string& dir) const {
  for (const auto& [path, hash] : input_files) {
    const auto it = now.find(path);
    if (it != now.end() && it->second == hash) continue;
    throw std::invalid_argument(
        "cannot resume the run in '" + dir + "': the file '" + path +
        "' it is built from has changed since its checkpoint (FNV-1a 64 " + hash + ", now " +
        (it == now.end() ? std::string("not used") : it->second) +
        "): the resumed half would run on another plant; restore the file, or start the run "
        "again into another folder");
  }
}

void CheckpointState::CheckFits(int task_count, const std::string& dir) const {
  const int done = progress.tasks_done;
  if (done < 0 || done > task_count ||
      progress.online_norm_y.size() != static_cast<std::size_t>(done) || progress.probe_runs < 0 ||
      progress.model_runs < -1) {
    throw std::invalid_argument("cannot resume: the checkpoint in '" + dir +
                                "' is malformed (its task count " + std::to_string(done) +
                                " does not fit the scene's " + std::to_string(task_count) +
                                " tasks or its own curve)");
  }
}

CheckpointState CheckpointState::FromJsonUnchecked(const Json& j) {
  CheckpointState c;
  c.scene = j.at("scene");
  c.scene_file = j.at("scene_file").get<std::string>();
  c.progress.tasks_done = IntegerAs<int>(j.at("tasks_done"), "tasks_done");
  c.progress.probe_runs = IntegerAs<long>(j.at("probe_runs"), "probe_runs");
  if (j.contains("model_runs"))
    c.progress.model_runs = IntegerAs<long>(j.at("model_runs"), "model_runs");
  c.learner = j.at("learner");
  c.noise = RngStateFromJson(j.at("noise"));
  c.progress.online_norm_y = NormsFromJson(j.at("online_norm_y"));
  for (const auto& [name, count] : j.at("outcomes").items())
    c.progress.outcomes[name] = IntegerAs<int>(count, "outcomes." + name);
  c.progress.physics_s = j.at("physics_s").get<double>();
  c.progress.learner_s = j.at("learner_s").get<double>();
  c.zero = HeldoutFromJson(j.at("zero"));
  for (const Json& e : j.value("event_zero", Json::array()))
    c.event_zero.push_back(HeldoutFromJson(e));
  for (const Json& s : j.at("snapshots")) {
    c.snapshots.push_back({IntegerAs<int>(s.at("tasks"), "snapshots[].tasks"),
                           LearningRuns::FromJson(s.at("runs")), HeldoutFromJson(s)});
  }
  const Json& inputs = j.at("inputs");
  c.input_files = inputs.at("files").get<std::map<std::string, std::string>>();
  c.cache_entries = inputs.at("cache").get<std::map<std::string, std::string>>();
  c.cache_dir = inputs.at("cache_dir").get<std::string>();
  return c;
}

std::string KeepRows(const std::string& path, int rows) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot resume: '" + path + "' is missing");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::size_t end = 0;
  for (int line = 0; line <= rows; ++line) {  // the header and `rows` complete lines
    const std::size_t nl = text.find('\n', end);
    if (nl == std::string::npos) {
      throw std::runtime_error("cannot resume: '" + path +
                               "' has fewer rows than the checkpoint (" + std::to_string(rows) +
                               ")");
    }
    end = nl + 1;
  }
  return text.substr(0, end);
}

Json OpenCheckpoint(const std::string& dir) {
  const std::string path = dir + "/checkpoint.json";
  if (!std::ifstream(path))
    throw std::runtime_error("cannot resume: no checkpoint in '" + dir + "'");
  const std::string what = "checkpoint '" + path + "'";
  return OpenSealedJson(ReadTextFileAtMost(path, JsonLimits{}.max_bytes, what), kCheckpointFormat,
                        kCheckpointVersion, what);
}

}  // namespace taskff
