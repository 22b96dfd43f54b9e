// Physical domains of ports (DESIGN.md): an across and a through variable, or a causal signal.
#pragma once
#include <string>

namespace lever {

struct Domain {
  const char* name;
  const char* across;  // signal ports: "" (the port itself is the variable)
  const char* through;
  const char* across_unit;
  const char* through_unit;
  bool is_signal;
  bool is_output;  // signal output (drives its net)
};

// nullptr for an unknown domain name.
const Domain* find_domain(const std::string& name);
// "electrical, rotational, ..." for messages.
std::string domain_names();

}  // namespace lever
