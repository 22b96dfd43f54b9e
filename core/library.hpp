// The component library: component types read from TOML files (components/*.toml and user files).
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/declarations.hpp"

namespace lever {

// A type may `extends` partials (OnePort, PartialCompliant, ...): their ports, parameters, variables,
// equations and tables are copied in, and its own declarations of an inherited parameter or variable
// replace the fields they write. A partial may be in any file loaded before or with the type.
class Library {
 public:
  // Reads every type of a library file. A type defined twice (in any file) is an error naming both
  // places; a file already loaded is not read again.
  void load_file(const std::string& path);
  // Reads every *.toml file of a directory, in name order.
  void load_directory(const std::string& dir);
  // A file or a directory (a named library).
  void load(const std::string& path);
  // The standard library: $LEVER_COMPONENTS (if set) or the components/ folder of the source tree.
  static Library standard();
  // Named libraries ([model] library = ["volt"]): the folders of $LEVER_LIBRARIES (if set) or of
  // the libraries/ folder of the source tree.
  static std::string named_libraries_dir();
  static std::vector<std::string> named_libraries();

  const ComponentType* find(const std::string& name) const;
  const std::map<std::string, ComponentType>& types() const { return types_; }

  using BaseLookup = std::function<const ComponentType&(const std::string& name, const SourceLoc& where)>;

 private:
  struct UnreadType {
    const toml::table* table;  // in documents_
    std::string file;
    SourceLoc where;
  };
  void add_types_of(const std::string& path);
  const ComponentType& read_unread(const std::string name, const SourceLoc wanted_at, std::vector<std::string>& open);
  void read_all_unread();

  std::map<std::string, ComponentType> types_;
  std::map<std::string, UnreadType> unread_;  // parsed, waiting for the partials they extend
  std::set<std::string> loaded_;              // canonical paths of the files read
  std::vector<std::shared_ptr<toml::table>> documents_;  // parsed files of the unread types
};

// A `[model] library` entry: a path ending in .toml (relative to `base_dir`), or the name of a
// named library (a folder of Library::named_libraries_dir()); an unknown name is an error at `where`.
std::string library_location(const std::string& written, const std::string& base_dir, const SourceLoc& where);
// Adds the named library to what the netlist loads, once (for an edit that adds its parts).
void use_library(Netlist& netlist, const std::string& name);

// Shared by library types (composite types) and netlists.
InstanceDecl read_instance(const std::string& name, const toml::table& table, const std::string& file,
                           const SourceLoc& where);
std::vector<ConnectionDecl> read_connections(const toml::node& node, const std::string& file);

}  // namespace lever
