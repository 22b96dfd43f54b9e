// Reading a netlist: instances, connections, settings.
#pragma once
#include <initializer_list>
#include <string>

#include "core/declarations.hpp"

namespace lever {

// The top-level tables a netlist (or a variant) may have. [plots] and [modes] are the CLI's,
// read through inherited_section (core/netlist_variant.hpp).
inline constexpr std::initializer_list<const char*> kNetlistSections = {"model", "settings", "components", "connections", "summary", "plots", "modes", "diagnose"};

Netlist read_netlist(const std::string& path);

}  // namespace lever
