#include "core/domains.hpp"

namespace lever {
namespace {

// The through variable is positive flowing INTO the component.
constexpr Domain kDomains[] = {
    {"electrical", "v", "i", "V", "A", false, false},
    {"rotational", "w", "tau", "rad/s", "N*m", false, false},
    {"translational", "v", "f", "m/s", "N", false, false},
    {"thermal", "T", "Q", "K", "W", false, false},
    {"input", "", "", "", "", true, false},
    {"output", "", "", "", "", true, true},
};

}  // namespace

const Domain* find_domain(const std::string& name) {
  for (const Domain& d : kDomains)
    if (name == d.name) return &d;
  return nullptr;
}

std::string domain_names() {
  std::string out;
  for (const Domain& d : kDomains) out += (out.empty() ? "" : ", ") + std::string(d.name);
  return out;
}

}  // namespace lever
