#include "core/parser.hpp"
#include "core/number_text.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <optional>
#include <span>

#include "core/error.hpp"

namespace lever {
namespace {

constexpr std::array<std::string_view, 9> kKeywords = {"if",  "then", "elseif", "else", "and",
                                                       "or", "not",  "true",   "false"};

struct Token {
  enum class Type {
    Number,
    Identifier,
    Symbol,  // operators, punctuation and keywords
    End,
  };
  Type type = Type::End;
  std::string text;
  int column = 0;  // 1-based
};

[[noreturn]] void fail(const std::string& message, int column) {
  throw InputError(message, SourceLoc{"", 0, column});
}

bool is_identifier_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_identifier_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

// Splits the text into tokens on demand, so that errors come out in source order.
class Lexer {
 public:
  explicit Lexer(std::string_view text) : text_(text) {}

  Token next() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    const int column = static_cast<int>(pos_) + 1;
    if (pos_ == text_.size()) return {Token::Type::End, "", column};
    const char c = text_[pos_];
    if (is_digit(c) || (c == '.' && is_digit(peek(1)))) return number(column);
    if (is_identifier_start(c)) return word(column);
    return symbol(column);
  }

 private:
  char peek(std::size_t ahead) const { return pos_ + ahead < text_.size() ? text_[pos_ + ahead] : '\0'; }

  void skip_digits() {
    while (is_digit(peek(0))) ++pos_;
  }

  // 1 | 1.5 | .5 | 1. | 1e-3 | 2.5E+4
  Token number(int column) {
    const std::size_t start = pos_;
    skip_digits();
    if (peek(0) == '.') {
      ++pos_;
      skip_digits();
    }
    bool well_formed = true;
    if (peek(0) == 'e' || peek(0) == 'E') {
      ++pos_;
      if (peek(0) == '+' || peek(0) == '-') ++pos_;
      well_formed = is_digit(peek(0));
      skip_digits();
    }
    // "2x" or "1.2.3" is one malformed number, not a number followed by something.
    while (is_identifier_char(peek(0)) || peek(0) == '.') {
      well_formed = false;
      ++pos_;
    }
    std::string text(text_.substr(start, pos_ - start));
    if (!well_formed) fail("malformed number '" + text + "'", column);
    return {Token::Type::Number, std::move(text), column};
  }

  Token word(int column) {
    const std::size_t start = pos_;
    while (is_identifier_char(peek(0))) ++pos_;
    std::string text(text_.substr(start, pos_ - start));
    const bool keyword = std::find(kKeywords.begin(), kKeywords.end(), text) != kKeywords.end();
    return {keyword ? Token::Type::Symbol : Token::Type::Identifier, std::move(text), column};
  }

  Token symbol(int column) {
    static constexpr std::array<std::string_view, 5> kTwoChar = {"<=", ">=", "==", "<>", "!="};
    static constexpr std::string_view kOneChar = "+-*/^()[],.=<>";
    const std::string_view two = text_.substr(pos_, 2);
    if (std::find(kTwoChar.begin(), kTwoChar.end(), two) != kTwoChar.end()) {
      pos_ += 2;
      return {Token::Type::Symbol, std::string(two), column};
    }
    if (kOneChar.find(text_[pos_]) != std::string_view::npos) {
      return {Token::Type::Symbol, std::string(1, text_[pos_++]), column};
    }
    // Report a multi-byte UTF-8 character whole rather than its first byte.
    std::size_t length = 1;
    while ((static_cast<unsigned char>(peek(length)) & 0xC0) == 0x80) ++length;
    fail("unknown character '" + std::string(text_.substr(pos_, length)) + "'", column);
  }

  std::string_view text_;
  std::size_t pos_ = 0;
};

struct OperatorSpelling {
  std::string_view text;
  Op op;
};

constexpr OperatorSpelling kOr[] = {{"or", Op::Or}};
constexpr OperatorSpelling kAnd[] = {{"and", Op::And}};
constexpr OperatorSpelling kRelations[] = {{"<", Op::Lt},  {"<=", Op::Le}, {">", Op::Gt}, {">=", Op::Ge},
                                           {"==", Op::Eq}, {"<>", Op::Ne}, {"!=", Op::Ne}};
constexpr OperatorSpelling kAdditive[] = {{"+", Op::Add}, {"-", Op::Sub}};
constexpr OperatorSpelling kMultiplicative[] = {{"*", Op::Mul}, {"/", Op::Div}};

Ast make_node(Ast::Kind kind, int column, std::vector<Ast> children = {}) {
  Ast ast;
  ast.kind = kind;
  ast.children = std::move(children);
  ast.column = column;
  return ast;
}

// The operands are moved in: a braced list would copy them, and copying the left operand of
// every link of a chain made a sum of n terms cost n^2.
Ast make_operator(Ast::Kind kind, const Token& token, Op op, Ast first, std::optional<Ast> second = {}) {
  std::vector<Ast> operands;
  operands.reserve(second ? 2 : 1);
  operands.push_back(std::move(first));
  if (second) operands.push_back(std::move(*second));
  Ast ast = make_node(kind, token.column, std::move(operands));
  ast.text = token.text;
  ast.op = op;
  return ast;
}

// How deeply parentheses, unary operators, calls and if-expressions may nest. The parser and the
// passes over its tree recurse once per level; a bound keeps hostile input from overflowing the
// stack, and no equation a person writes comes near it.
constexpr int kMaxNesting = 500;

// Recursive descent, one method per grammar rule (see parser.hpp).
class Parser {
 public:
  // `what` names the input in messages: "equation" or "expression".
  Parser(std::string_view text, std::string what) : lexer_(text), what_(std::move(what)) {
    current_ = lexer_.next();
  }

  Ast expression() {
    const Nesting level(*this);
    return at("if") ? if_expression() : disjunction();
  }

  bool at(std::string_view symbol) const {
    return current_.type == Token::Type::Symbol && current_.text == symbol;
  }
  const Token& current() const { return current_; }

  Token take() {
    Token taken = std::move(current_);
    current_ = lexer_.next();
    return taken;
  }

  void expect(std::string_view symbol) {
    if (at(symbol)) {
      take();
      return;
    }
    if (current_.type == Token::Type::End) {
      fail("unexpected end of " + what_ + ", expected '" + std::string(symbol) + "'", current_.column);
    }
    fail("expected '" + std::string(symbol) + "' but found '" + current_.text + "'", current_.column);
  }

  void expect_end() const {
    if (current_.type != Token::Type::End) {
      fail("expected end of " + what_ + " but found '" + current_.text + "'", current_.column);
    }
  }

 private:
  // One level deeper for as long as it lives.
  class Nesting {
   public:
    explicit Nesting(Parser& parser) : parser_(parser) {
      if (++parser_.nesting_ > kMaxNesting)
        fail("the " + parser_.what_ + " nests more than " + std::to_string(kMaxNesting) + " levels deep",
             parser_.current_.column);
    }
    ~Nesting() { --parser_.nesting_; }
    Nesting(const Nesting&) = delete;
    Nesting& operator=(const Nesting&) = delete;

   private:
    Parser& parser_;
  };

  Ast if_expression() {
    const Token if_token = take();
    std::vector<Ast> parts;
    while (true) {
      parts.push_back(expression());
      expect("then");
      parts.push_back(expression());
      if (!at("elseif")) break;
      take();
    }
    expect("else");
    parts.push_back(expression());
    return make_node(Ast::Kind::If, if_token.column, std::move(parts));
  }

  // Left-associative chain: operand (op operand)*, with op from `ops`.
  Ast left_associative(Ast (Parser::*operand)(), std::span<const OperatorSpelling> ops) {
    Ast lhs = (this->*operand)();
    while (const OperatorSpelling* spelling = current_operator(ops)) {
      const Token op_token = take();
      Ast rhs = (this->*operand)();
      lhs = make_operator(Ast::Kind::Binary, op_token, spelling->op, std::move(lhs), std::move(rhs));
    }
    return lhs;
  }

  const OperatorSpelling* current_operator(std::span<const OperatorSpelling> ops) const {
    for (const OperatorSpelling& spelling : ops) {
      if (at(spelling.text)) return &spelling;
    }
    return nullptr;
  }

  Ast disjunction() { return left_associative(&Parser::conjunction, kOr); }
  Ast conjunction() { return left_associative(&Parser::negation, kAnd); }

  Ast negation() {
    if (!at("not")) return relation();
    const Nesting level(*this);
    const Token not_token = take();
    return make_operator(Ast::Kind::Unary, not_token, Op::Not, negation());
  }

  // At most one relation: "a < b < c" is an error.
  Ast relation() {
    Ast lhs = sum();
    const OperatorSpelling* spelling = current_operator(kRelations);
    if (!spelling) return lhs;
    const Token op_token = take();
    Ast rhs = sum();
    return make_operator(Ast::Kind::Binary, op_token, spelling->op, std::move(lhs), std::move(rhs));
  }

  Ast sum() { return left_associative(&Parser::product, kAdditive); }
  Ast product() { return left_associative(&Parser::unary, kMultiplicative); }

  Ast unary() {
    const Nesting level(*this);
    if (at("+")) {
      take();
      return unary();
    }
    if (!at("-")) return power();
    const Token minus = take();
    return make_operator(Ast::Kind::Unary, minus, Op::Neg, unary());
  }

  // The exponent is a unary, so 2^-1 works and 2^3^2 = 2^(3^2); -x^2 = -(x^2) follows from unary().
  Ast power() {
    Ast base = primary();
    if (!at("^")) return base;
    const Token caret = take();
    Ast exponent = unary();
    return make_operator(Ast::Kind::Binary, caret, Op::Pow, std::move(base), std::move(exponent));
  }

  Ast primary() {
    switch (current_.type) {
      case Token::Type::Number:
        return number();
      case Token::Type::Identifier:
        return name_or_call();
      case Token::Type::End:
        fail("unexpected end of " + what_, current_.column);
      case Token::Type::Symbol:
        break;
    }
    if (at("true") || at("false")) {
      Ast ast = make_node(Ast::Kind::Boolean, current_.column);
      ast.number = at("true") ? 1.0 : 0.0;
      take();
      return ast;
    }
    if (at("(")) {
      take();
      Ast inner = expression();
      expect(")");
      return inner;
    }
    if (at("if")) fail("an if-expression inside a larger expression must be in parentheses", current_.column);
    fail("expected an expression but found '" + current_.text + "'", current_.column);
  }

  Ast number() {
    const Token token = take();
    Ast ast = make_node(Ast::Kind::Number, token.column);
    // from_chars does not take a leading '.', which the language allows.
    const std::string digits = token.text.front() == '.' ? "0" + token.text : token.text;
    const auto [ptr, error] = std::from_chars(digits.data(), digits.data() + digits.size(), ast.number);
    if (error != std::errc() || ptr != digits.data() + digits.size()) {
      fail("number out of range '" + token.text + "'", token.column);
    }
    return ast;
  }

  Ast name_or_call() {
    Ast ast = make_node(Ast::Kind::Name, current_.column);
    ast.text = take().text;
    while (true) {
      if (at("[")) {
        take();
        ast.text += "[" + array_index() + "]";
        expect("]");
      }
      if (!at(".")) break;
      take();
      if (current_.type != Token::Type::Identifier) {
        fail("expected a name after '.' but found " + describe_current(), current_.column);
      }
      ast.text += "." + take().text;
    }
    if (at("(")) {
      ast.kind = Ast::Kind::Call;
      ast.children = arguments();
    }
    return ast;
  }

  std::string array_index() {
    const bool is_integer = current_.type == Token::Type::Number &&
                            std::all_of(current_.text.begin(), current_.text.end(), is_digit);
    if (!is_integer) fail("expected an integer index but found " + describe_current(), current_.column);
    return take().text;
  }

  std::vector<Ast> arguments() {
    expect("(");
    std::vector<Ast> args;
    if (!at(")")) {
      args.push_back(expression());
      while (at(",")) {
        take();
        args.push_back(expression());
      }
    }
    expect(")");
    return args;
  }

  std::string describe_current() const {
    return current_.type == Token::Type::End ? "end of " + what_ : "'" + current_.text + "'";
  }

  Lexer lexer_;
  std::string what_;
  Token current_;
  int nesting_ = 0;
};


// Functions whose first argument names a table, not a variable.
bool is_table_function(const std::string& name) { return name == "table1" || name == "table2"; }

}  // namespace

Ast parse_expression(std::string_view text) {
  Parser parser(text, "expression");
  Ast ast = parser.expression();
  parser.expect_end();
  return ast;
}

EquationAst parse_equation(std::string_view text) {
  Parser parser(text, "equation");
  EquationAst equation;
  equation.lhs = parser.expression();
  parser.expect("=");
  equation.rhs = parser.expression();
  if (parser.at("=")) {
    fail("an equation has exactly one '='; use '==' to compare", parser.current().column);
  }
  parser.expect_end();
  return equation;
}

std::string to_string(const Ast& ast) {
  switch (ast.kind) {
    case Ast::Kind::Number:
      return number_text(ast.number);
    case Ast::Kind::Boolean:
      return ast.number != 0.0 ? "true" : "false";
    case Ast::Kind::Name:
      return ast.text;
    case Ast::Kind::Unary: {
      const std::string separator = ast.op == Op::Not ? " " : "";
      return "(" + ast.text + separator + to_string(ast.children[0]) + ")";
    }
    case Ast::Kind::Binary:
      return "(" + to_string(ast.children[0]) + " " + ast.text + " " + to_string(ast.children[1]) + ")";
    case Ast::Kind::Call: {
      std::string out = ast.text + "(";
      for (std::size_t i = 0; i < ast.children.size(); ++i) {
        out += (i > 0 ? ", " : "") + to_string(ast.children[i]);
      }
      return out + ")";
    }
    case Ast::Kind::If: {
      std::string out = "(if";
      const std::size_t last = ast.children.size() - 1;
      for (std::size_t i = 0; i < last; i += 2) {
        out += (i > 0 ? " elseif " : " ") + to_string(ast.children[i]) + " then " +
               to_string(ast.children[i + 1]);
      }
      return out + " else " + to_string(ast.children[last]) + ")";
    }
  }
  return {};
}

void collect_names(const Ast& ast, std::vector<std::string>& names) {
  if (ast.kind == Ast::Kind::Name) {
    if (std::find(names.begin(), names.end(), ast.text) == names.end()) names.push_back(ast.text);
    return;
  }
  const bool first_is_table = ast.kind == Ast::Kind::Call && is_table_function(ast.text);
  for (std::size_t i = first_is_table ? 1 : 0; i < ast.children.size(); ++i) {
    collect_names(ast.children[i], names);
  }
}

}  // namespace lever
