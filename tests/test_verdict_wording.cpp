// The verdict's first words say what kind of effect was found: a part the model left out, a
// parameter it has wrong, or a sensor's offset. A later round's candidate refits the effects found
// before it (diagnose/joint_candidate.hpp), so its edit carries their changes too; only its own
// part may decide the wording.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/model.hpp"
#include "diagnose/candidates.hpp"
#include "diagnose/declared_tolerance.hpp"
#include "diagnose/gates.hpp"
#include "diagnose/joint_candidate.hpp"
#include "tests/support/run_lever.hpp"

namespace {

using lever::test::source_path;
namespace diagnose = lever::diagnose;

diagnose::Candidate find(const std::vector<diagnose::Candidate>& library, const std::string& effect) {
  const auto it = std::find_if(library.begin(), library.end(), [&](const diagnose::Candidate& c) { return c.effect == effect; });
  EXPECT_NE(it, library.end()) << effect;
  return it == library.end() ? diagnose::Candidate{} : *it;
}

std::string explained(const diagnose::Candidate& candidate, const diagnose::EffectEdit& inserted) {
  diagnose::CandidateResult result;
  result.effect = candidate.effect;
  return diagnose::verdict_explanation(candidate, result, {}, {}, inserted);
}

TEST(VerdictWording, ALoadFoundAfterAParameterChangeIsOneTheModelLeftOut) {
  const std::string path = source_path("models/bmw_i3.toml");
  const auto model = lever::load_model(path);
  const auto library = diagnose::candidate_library(*model, {}, {}, {}, false, diagnose::declared_tolerances(path, *model));
  const diagnose::Candidate load = find(library, "constant_load"), capacity = find(library, "capacity_error");
  ASSERT_TRUE(load.edit && capacity.edit);

  EXPECT_EQ(explained(load, {}).rfind("The model left out constant_load", 0), 0u) << explained(load, {});
  EXPECT_EQ(explained(capacity, {}).rfind("The model has ", 0), 0u) << explained(capacity, {});

  const std::vector<diagnose::FittedEffect> earlier{{capacity, {0.95 * capacity.parameters[0].none}}};
  const diagnose::EffectEdit inserted = diagnose::inserted_edit(earlier);
  ASSERT_FALSE(inserted.changed.empty()) << "the capacity changes a parameter the model has";
  const std::string later = explained(diagnose::refitting_earlier(load, earlier), inserted);
  EXPECT_EQ(later.rfind("The model left out constant_load", 0), 0u) << later;
  // and the other way round: a parameter change found after a load is still one
  const std::vector<diagnose::FittedEffect> load_first{{load, {500.0}}};
  const std::string change = explained(diagnose::refitting_earlier(capacity, load_first), diagnose::inserted_edit(load_first));
  EXPECT_EQ(change.rfind("The model has ", 0), 0u) << change;
}

}  // namespace
