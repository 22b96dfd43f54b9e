#include "core/assert_statement.hpp"

#include <cctype>

#include "core/error.hpp"

namespace lever {
namespace {

[[noreturn]] void fail(const std::string& message, std::size_t index) {
  throw InputError(message, SourceLoc{"", 0, static_cast<int>(index) + 1});
}

std::size_t skip_spaces(std::string_view text, std::size_t i) {
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  return i;
}

}  // namespace

std::optional<AssertAst> parse_assert(std::string_view text) {
  std::size_t i = skip_spaces(text, 0);
  if (text.substr(i, 6) != "assert") return std::nullopt;
  std::size_t open = skip_spaces(text, i + 6);
  if (open >= text.size() || text[open] != '(') return std::nullopt;  // a variable named assert...
  // The message is the one string literal; the condition is everything before its comma.
  const std::size_t quote = text.find('"', open);
  if (quote == std::string_view::npos) fail("assert needs a message: assert(condition, \"message\")", open);
  const std::size_t close_quote = text.find('"', quote + 1);
  if (close_quote == std::string_view::npos) fail("unterminated message string", quote);
  std::size_t comma = quote;
  while (comma > open && text[comma] != ',') --comma;
  if (comma == open) fail("assert needs a condition before its message", quote);
  for (std::size_t k = comma + 1; k < quote; ++k)
    if (!std::isspace(static_cast<unsigned char>(text[k]))) fail("expected the message string after ','", k);
  AssertAst out;
  const std::string_view condition = text.substr(open + 1, comma - open - 1);
  try {
    out.condition = parse_expression(condition);
  } catch (const InputError& e) {
    fail(e.what(), open + static_cast<std::size_t>(e.where().column));
  }
  out.message = std::string(text.substr(quote + 1, close_quote - quote - 1));
  std::size_t k = skip_spaces(text, close_quote + 1);
  if (k < text.size() && text[k] == ',') {
    const std::size_t start = skip_spaces(text, k + 1);
    std::size_t end = start;
    while (end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) || text[end] == '.' || text[end] == '_'))
      ++end;
    const std::string_view level = text.substr(start, end - start);
    if (level == "warning" || level == "AssertionLevel.warning") out.warning = true;
    else if (level != "error" && level != "AssertionLevel.error")
      fail("the level of an assert is error or warning, not '" + std::string(level) + "'", start);
    k = skip_spaces(text, end);
  }
  if (k >= text.size() || text[k] != ')') fail("expected ')' to close the assert", k);
  k = skip_spaces(text, k + 1);
  if (k != text.size()) fail("unexpected text after the assert", k);
  return out;
}

}  // namespace lever
