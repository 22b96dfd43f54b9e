// The component library: component types read from TOML files (components/*.toml and user files).
#pragma once
#include <map>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/declarations.hpp"

namespace lever {

class Library {
 public:
  // Reads every type of a library file. A type defined twice (in any file) is an error naming both places.
  void load_file(const std::string& path);
  // Reads every *.toml file of a directory, in name order.
  void load_directory(const std::string& dir);
  // The standard library: $LEVER_COMPONENTS (if set) or the components/ folder of the source tree.
  static Library standard();

  const ComponentType* find(const std::string& name) const;
  const std::map<std::string, ComponentType>& types() const { return types_; }

 private:
  std::map<std::string, ComponentType> types_;
};

// Shared by library types (composite types) and netlists.
InstanceDecl read_instance(const std::string& name, const toml::table& table, const std::string& file,
                           const SourceLoc& where);
std::vector<ConnectionDecl> read_connections(const toml::node& node, const std::string& file);

}  // namespace lever
