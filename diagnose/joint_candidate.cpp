#include "diagnose/joint_candidate.hpp"

namespace lever::diagnose {
namespace {

std::vector<double> slice(const std::vector<double>& v, std::size_t from, std::size_t count) {
  return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(from), v.begin() + static_cast<std::ptrdiff_t>(from + count));
}

}  // namespace

EffectEdit inserted_edit(const std::vector<FittedEffect>& earlier) {
  EffectEdit e;
  for (const FittedEffect& f : earlier)
    if (f.candidate.edit) append_effect(e, f.candidate.edit(f.values));
  return e;
}

Candidate refitting_earlier(const Candidate& c, const std::vector<FittedEffect>& earlier) {
  if (!c.edit || earlier.empty()) return c;
  Candidate joint = c;
  for (const FittedEffect& f : earlier)
    for (std::size_t j = 0; j < f.candidate.parameters.size(); ++j) {
      FreeParameter p = f.candidate.parameters[j];
      p.none = f.values[j];
      p.prior = 0.0;
      p.calibrates = false;
      p.cap = false;  // it binds where it was fitted, or was left as written: Gauss-Newton settles it
      joint.parameters.push_back(p);
    }
  const std::size_t own = c.parameters.size();
  joint.first_required = true;
  joint.edit = [c, earlier, own](const std::vector<double>& v) {
    EffectEdit e;
    std::size_t at = own;
    for (const FittedEffect& f : earlier) {
      const std::size_t n = f.candidate.parameters.size();
      if (f.candidate.edit) append_effect(e, f.candidate.edit(slice(v, at, n)));
      at += n;
    }
    append_effect(e, c.edit(slice(v, 0, own)));
    return e;
  };
  joint.immaterial = [c, own](const std::vector<double>& v, const EffectSize& size) {
    return c.immaterial(slice(v, 0, own), size);
  };
  return joint;
}

std::vector<double> earlier_values(const Candidate& c, const std::vector<FittedEffect>& earlier, std::size_t k,
                                   const std::vector<double>& joint) {
  std::size_t at = c.parameters.size();
  for (std::size_t i = 0; i < k; ++i) at += earlier[i].candidate.parameters.size();
  return slice(joint, at, earlier[k].candidate.parameters.size());
}

}  // namespace lever::diagnose
