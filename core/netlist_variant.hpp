// Variants: a netlist that starts from another ([model] base = "...") and edits it instead of
// copying it: removes instances with the connection ends that name them, overrides or replaces
// instances, adds or replaces nets and summary entries (docs/netlist-format.md, "Variants").
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/declarations.hpp"

namespace lever {

struct BaseRef {
  std::string written;  // as in the variant
  std::string path;     // relative to the variant's directory
  SourceLoc where;
};

// The base a netlist's [model] names, if any; a base that cannot be found is an InputError at the
// `base` key. `open_files` are the netlists being read (canonical paths): a base among them is a cycle.
std::optional<BaseRef> variant_base(const toml::table& root, const std::string& file,
                                    const std::vector<std::string>& open_files);

// Applies the variant's edits (all but [settings], which the caller merges) to `net`, its base as read.
void apply_variant(const toml::table& root, const std::string& file, const BaseRef& base, Netlist& net);

// `error`, raised by checks after the edits (an unconnected input, a free shaft), with a note naming
// the variant's `remove` list when the component at fault lost connections to removed instances.
InputError explain_variant_error(const InputError& error, const Netlist& net);

// "variant of BASE: removed N instances (names), replaced M, changed K", one line per level.
std::vector<std::string> describe_variant(const Netlist& net);

// One entry [SECTION.KEY] of a top-level table the core does not read itself ([plots]).
struct SectionEntry {
  std::string key;
  const toml::node* value = nullptr;  // inside `document`, with its source positions
  SourceLoc where;                    // the key
  std::string file;                   // the netlist that wrote it (relative paths resolve beside it)
  std::shared_ptr<const toml::table> document;  // that netlist as parsed, kept alive for `value`
};

// What a variant's entry does to its base's of the same key: replace it ([plots]: a plot is
// written whole), or come after it, so that a reader can merge them name by name ([diagnose]:
// a variant declaring one more tolerance keeps its base's).
enum class SameKey { replaces, follows };

// The entries of [SECTION] of a netlist, through its bases when it is a variant: the base's
// first, each file's in the order written; a variant's entry replaces its base's of the same key
// (or follows it); a base's entry with a text naming an instance the variant removed is dropped
// (its key added to `dropped`). [SECTION] that is not a table is an InputError.
std::vector<SectionEntry> inherited_section(const std::string& netlist_path, const std::string& section,
                                            std::vector<std::string>* dropped = nullptr,
                                            SameKey same_key = SameKey::replaces);

}  // namespace lever
