#include "core/toml_reader.hpp"
#include "core/input_file.hpp"
#include "core/number_text.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace lever {

toml::table parse_toml_file(const std::string& path) {
  require_readable_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open file", SourceLoc{path, 0, 0});
  std::stringstream text;
  text << in.rdbuf();
  try {
    return toml::parse(text.str(), path);
  } catch (const toml::parse_error& e) {
    const auto& begin = e.source().begin;
    throw InputError("TOML syntax error: " + std::string(e.description()),
                     SourceLoc{path, static_cast<int>(begin.line), static_cast<int>(begin.column)});
  }
}

SourceLoc location(const toml::node& node, const std::string& file) {
  const auto& begin = node.source().begin;
  return SourceLoc{file, static_cast<int>(begin.line), static_cast<int>(begin.column)};
}

SourceLoc location(const toml::key& key, const std::string& file) {
  const auto& begin = key.source().begin;
  return SourceLoc{file, static_cast<int>(begin.line), static_cast<int>(begin.column)};
}

WrittenValue read_value(const toml::node& node, const std::string& file, const std::string& what) {
  WrittenValue out;
  out.where = location(node, file);
  out.base_dir = directory_of(file);
  if (auto i = node.as_integer()) {
    out.value = static_cast<double>(i->get());
  } else if (auto f = node.as_floating_point()) {
    out.value = f->get();
  } else if (auto s = node.as_string()) {
    out.value = s->get();
  } else if (auto b = node.as_boolean()) {
    out.value = b->get();
  } else {
    throw InputError(what + " must be a number, a string or a boolean", out.where);
  }
  return out;
}

std::string read_string(const toml::node& node, const std::string& file, const std::string& what) {
  if (auto s = node.as_string()) return s->get();
  throw InputError(what + " must be a string", location(node, file));
}

double read_finite_number(const toml::node& node, const std::string& file, const std::string& what) {
  double value = 0;
  if (auto i = node.as_integer()) value = static_cast<double>(i->get());
  else if (auto f = node.as_floating_point()) value = f->get();
  else throw InputError(what + " must be a number", location(node, file));
  if (!std::isfinite(value)) throw InputError(what + " = " + number_text(value) + " is not a finite number", location(node, file));
  return value;
}

std::vector<double> read_numbers(const toml::node& node, const std::string& file, const std::string& what) {
  const toml::array* array = node.as_array();
  if (!array) throw InputError(what + " must be an array of numbers", location(node, file));
  std::vector<double> out;
  out.reserve(array->size());
  for (const toml::node& element : *array) {
    if (!element.is_number()) throw InputError(what + " must contain only numbers", location(element, file));
    out.push_back(read_finite_number(element, file, what));
  }
  return out;
}

void expect_keys(const toml::table& table, const std::string& file, const std::string& what,
                 std::initializer_list<const char*> allowed) {
  for (auto&& [key, value] : table) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || key.str() == a;
    if (ok) continue;
    std::string list;
    for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    throw InputError("unknown key '" + std::string(key.str()) + "' in " + what + "; expected one of: " + list,
                     location(key, file));
  }
}

std::string directory_of(const std::string& path) {
  std::filesystem::path p(path);
  auto dir = p.parent_path();
  return dir.empty() ? std::string(".") : dir.string();
}

}  // namespace lever
