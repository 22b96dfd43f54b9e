// Small helpers over toml++ that keep source positions for error messages.
#pragma once
#include <string>

#include <toml++/toml.h>

#include "core/declarations.hpp"

namespace lever {

// Parses a TOML file; a syntax error becomes an InputError at its line:column.
toml::table parse_toml_file(const std::string& path);

SourceLoc location(const toml::node& node, const std::string& file);
SourceLoc location(const toml::key& key, const std::string& file);

// A number, string or boolean as written; anything else is an InputError naming `what`.
WrittenValue read_value(const toml::node& node, const std::string& file, const std::string& what);

// A string node (InputError naming `what` otherwise).
std::string read_string(const toml::node& node, const std::string& file, const std::string& what);

// A number (integer or float) that must be finite: nan and inf are InputErrors naming `what`.
double read_finite_number(const toml::node& node, const std::string& file, const std::string& what);

// An array of finite numbers.
std::vector<double> read_numbers(const toml::node& node, const std::string& file, const std::string& what);

// Rejects keys of `table` not in `allowed` ("unknown key 'x' in <what>; expected one of: ...").
void expect_keys(const toml::table& table, const std::string& file, const std::string& what,
                 std::initializer_list<const char*> allowed);

std::string directory_of(const std::string& path);

}  // namespace lever
