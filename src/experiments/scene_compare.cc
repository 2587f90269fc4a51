#include "src/experiments/scene_compare.h"

#include <algorithm>
#include <cmath>

#include "src/io/text.h"

namespace taskff {
namespace {

// "model": "scene" (the scene's offline model) or "plant" (the plant itself): whether it is
// the plant's.
bool ReadTrueModel(OptionReader* r, bool fallback) {
  const std::string model = r->String("model", fallback ? "plant" : "scene");
  if (model != "scene" && model != "plant") r->Fail("model", model, "must be scene or plant");
  return model == "plant";
}

}  // namespace

LearnerSpec ParseLearner(const Json& j, const std::string& context, const std::string& prefix) {
  OptionReader r(j, context, "field", prefix);
  r.String("comment", "");
  LearnerSpec spec;
  spec.name = r.String("name", "");
  if (spec.name.empty()) r.Fail("name", j.value("name", Json()), "is required");
  spec.label = r.String("label", spec.name);
  const Json* options = r.Object("options");
  spec.options = options != nullptr ? *options : Json::object();
  spec.true_model = ReadTrueModel(&r, false);
  r.Finish();
  spec.section = j;
  return spec;
}

namespace {

// compare.baseline: the label of one of compare.learners (the first when it is not given).
void ParseBaseline(OptionReader* c, Scene* s) {
  const std::string baseline = c->String("baseline", "");
  if (baseline.empty()) return;
  std::vector<std::string> labels;
  for (const LearnerSpec& l : s->compare_learners) labels.push_back(l.label);
  const auto it = std::find(labels.begin(), labels.end(), baseline);
  if (it == labels.end()) {
    const std::string hint = Suggestion(baseline, labels);
    c->Fail("baseline", baseline,
            "must be the label of one of compare.learners" +
                (hint.empty() ? std::string() : " (" + hint + ")"));
  }
  s->compare_baseline = static_cast<std::size_t>(it - labels.begin());
}

// A comparison's learner: its own learner object, or — "from": "learner" — the scene's
// learner under this entry's label and model, its options patched by this entry's (a JSON
// merge patch, RFC 7386: an option given replaces the scene's, a nested object merges,
// null removes one), so that an ablation names only what it changes.
LearnerSpec ParseCompareLearner(const Json& j, const std::string& context,
                                const std::string& prefix, const LearnerSpec& scene_learner) {
  if (!j.is_object() || !j.contains("from")) return ParseLearner(j, context, prefix);
  OptionReader r(j, context, "field", prefix);
  r.String("comment", "");
  const std::string from = r.String("from", "");
  if (from != "learner") r.Fail("from", j.at("from"), "must be learner (the scene's learner)");
  if (j.contains("name")) {
    r.Fail("name", j.at("name"), "must not be given with from (the scene's learner names it)");
  }
  LearnerSpec spec = scene_learner;
  spec.label = r.String("label", scene_learner.label);
  if (const Json* patch = r.Object("options")) spec.options.merge_patch(*patch);
  spec.true_model = ReadTrueModel(&r, scene_learner.true_model);
  r.Finish();
  spec.section = {{"label", spec.label}, {"name", spec.name}, {"options", spec.options}};
  if (spec.true_model) spec.section["model"] = "plant";
  return spec;
}

}  // namespace

// "compare": the learners, seeds and table columns of taskff compare.
void ParseCompare(OptionReader* top, const std::string& context, Scene* s) {
  const Json* compare = top->Object("compare");
  if (compare == nullptr) return;
  OptionReader c(*compare, context, "field", "compare.");
  c.String("comment", "");
  if (const Json* list = c.Raw("learners")) {
    if (!list->is_array() || list->empty()) c.Fail("learners", *list, "must be a non-empty array");
    for (std::size_t i = 0; i < list->size(); ++i) {
      const std::string prefix = "compare.learners[" + std::to_string(i) + "].";
      s->compare_learners.push_back(ParseCompareLearner(list->at(i), context, prefix, s->learner));
      for (std::size_t j = 0; j < i;
           ++j) {  // a label names the runs' folders: two must differ there too
        if (SafeName(s->compare_learners[j].label) == SafeName(s->compare_learners.back().label)) {
          throw std::invalid_argument(
              context + ": field '" + prefix + "label' = \"" + s->compare_learners.back().label +
              "\": the runs of compare.learners[" + std::to_string(j) + "] (\"" +
              s->compare_learners[j].label + "\") have that folder name; labels must differ");
        }
      }
    }
  }
  for (double seed : c.NumberVector("seeds", {1, 2, 3, 4, 5})) {
    if (!(seed >= 0 && seed <= static_cast<double>(kMaxSeed)) || seed != std::floor(seed)) {
      c.Fail("seeds", compare->at("seeds"),
             "every entry must be an integer in [0, " + std::to_string(kMaxSeed) + "]");
    }
    if (std::find(s->compare_seeds.begin(), s->compare_seeds.end(),
                  static_cast<std::uint64_t>(seed)) != s->compare_seeds.end()) {
      c.Fail("seeds", compare->at("seeds"), "the seed " + FormatDouble(seed) + " is given twice");
    }
    s->compare_seeds.push_back(static_cast<std::uint64_t>(seed));
  }
  s->compare_table_at = c.IntVector("table_at", {}, 0, /*allow_empty=*/true, kMaxTaskCount);
  for (int at : s->compare_table_at) {
    if (at != s->task_count &&
        std::find(s->heldout_at.begin(), s->heldout_at.end(), at) == s->heldout_at.end()) {
      // Where heldout.at was set and this list was not, the mend is to set both.
      c.Fail("table_at", s->compare_table_at,
             "every entry must be a held-out checkpoint (heldout.at or tasks.count): " +
                 std::to_string(at) + " is not (heldout.at = " + Json(s->heldout_at).dump() +
                 ", tasks.count = " + std::to_string(s->task_count) +
                 "); a setting of heldout.at needs one of compare.table_at from its entries");
    }
  }
  ParseBaseline(&c, s);
  c.Finish();
}

}  // namespace taskff
