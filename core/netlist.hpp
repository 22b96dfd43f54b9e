// Reading a netlist: instances, connections, settings.
#pragma once
#include <string>

#include "core/declarations.hpp"

namespace lever {

Netlist read_netlist(const std::string& path);

}  // namespace lever
