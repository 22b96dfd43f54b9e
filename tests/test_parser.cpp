#include "core/parser.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace lever {
namespace {

std::string parsed(const std::string& text) { return to_string(parse_expression(text)); }

// Runs `parse`, which must throw an InputError with exactly this message and column.
void expect_error(const std::function<void()>& parse, const std::string& message, int column) {
  try {
    parse();
    ADD_FAILURE() << "no error, expected: " << message;
  } catch (const InputError& error) {
    EXPECT_EQ(error.what(), message);
    EXPECT_EQ(error.where().column, column) << message;
    EXPECT_EQ(error.where().line, 0);
    EXPECT_TRUE(error.where().file.empty());
  }
}

void expect_equation_error(const std::string& text, const std::string& message, int column) {
  SCOPED_TRACE(text);
  expect_error([&] { parse_equation(text); }, message, column);
}

TEST(Parser, ArithmeticPrecedenceAndLeftAssociativity) {
  EXPECT_EQ(parsed("a + b*c"), "(a + (b * c))");
  EXPECT_EQ(parsed("a*b + c*d"), "((a * b) + (c * d))");
  EXPECT_EQ(parsed("a - b - c"), "((a - b) - c)");
  EXPECT_EQ(parsed("a / b / c"), "((a / b) / c)");
  EXPECT_EQ(parsed("a / b * c"), "((a / b) * c)");
  EXPECT_EQ(parsed("(a + b) * c"), "((a + b) * c)");
}

TEST(Parser, UnaryMinusBindsLooserThanPower) {
  EXPECT_EQ(parsed("-x^2"), "(-(x ^ 2))");
  EXPECT_EQ(parsed("2^-1"), "(2 ^ (-1))");
  EXPECT_EQ(parsed("2^3^2"), "(2 ^ (3 ^ 2))");
  EXPECT_EQ(parsed("-a*b"), "((-a) * b)");
  EXPECT_EQ(parsed("a*-b"), "(a * (-b))");
  EXPECT_EQ(parsed("--x"), "(-(-x))");
  EXPECT_EQ(parsed("+x"), "x");
  EXPECT_EQ(parsed("-c*w^2*sign(w)"), "(((-c) * (w ^ 2)) * sign(w))");
}

TEST(Parser, RelationsAndLogic) {
  EXPECT_EQ(parsed("a + 1 < b*2"), "((a + 1) < (b * 2))");
  EXPECT_EQ(parsed("a < b and c >= d or not e == f"), "(((a < b) and (c >= d)) or (not (e == f)))");
  EXPECT_EQ(parsed("a or b or c"), "((a or b) or c)");
  EXPECT_EQ(parsed("a and b and c"), "((a and b) and c)");
  EXPECT_EQ(parsed("a or b and c"), "(a or (b and c))");
  EXPECT_EQ(parsed("not not a"), "(not (not a))");
  EXPECT_EQ(parsed("a <= b"), "(a <= b)");
  EXPECT_EQ(parsed("a > b"), "(a > b)");
  // Both spellings of "not equal" are kept as written.
  EXPECT_EQ(parsed("a <> b"), "(a <> b)");
  EXPECT_EQ(parsed("a != b"), "(a != b)");
  EXPECT_EQ(parsed("true and false"), "(true and false)");
}

TEST(Parser, OperatorsMapToExpressionOps) {
  const Ast ne = parse_expression("a != b");
  EXPECT_EQ(ne.kind, Ast::Kind::Binary);
  EXPECT_EQ(ne.op, Op::Ne);
  EXPECT_EQ(parse_expression("a <> b").op, Op::Ne);
  EXPECT_EQ(parse_expression("a == b").op, Op::Eq);
  EXPECT_EQ(parse_expression("a ^ b").op, Op::Pow);
  EXPECT_EQ(parse_expression("-a").op, Op::Neg);
  EXPECT_EQ(parse_expression("not a").op, Op::Not);
  EXPECT_EQ(parse_expression("a or b").op, Op::Or);
}

TEST(Parser, IfElseifChains) {
  EXPECT_EQ(parsed("if a then 1 else 2"), "(if a then 1 else 2)");
  EXPECT_EQ(parsed("if a < 0 then -1 elseif a > 0 then 1 else 0"),
            "(if (a < 0) then (-1) elseif (a > 0) then 1 else 0)");
  EXPECT_EQ(parsed("if a then if b then 1 else 2 else 3"), "(if a then (if b then 1 else 2) else 3)");
  EXPECT_EQ(parsed("1 + (if c then a else b)"), "(1 + (if c then a else b))");
  EXPECT_EQ(parsed("f(if c then a else b, x)"), "f((if c then a else b), x)");

  const Ast chain = parse_expression("if a then 1 elseif b then 2 else 3");
  EXPECT_EQ(chain.kind, Ast::Kind::If);
  EXPECT_EQ(chain.children.size(), 5u);
  EXPECT_EQ(chain.column, 1);
}

TEST(Parser, DottedAndIndexedNames) {
  const Ast name = parse_expression("capacitor[1].v");
  EXPECT_EQ(name.kind, Ast::Kind::Name);
  EXPECT_EQ(name.text, "capacitor[1].v");
  EXPECT_EQ(parsed("a.w"), "a.w");
  EXPECT_EQ(parsed("x[12]"), "x[12]");
  EXPECT_EQ(parsed("bus.line[3].node[2].v"), "bus.line[3].node[2].v");
  EXPECT_EQ(parsed("p.v - n.v"), "(p.v - n.v)");
  EXPECT_EQ(parsed("_a1.b_2"), "_a1.b_2");
}

TEST(Parser, FunctionCalls) {
  const Ast call = parse_expression("atan2(y, x + 1)");
  EXPECT_EQ(call.kind, Ast::Kind::Call);
  EXPECT_EQ(call.text, "atan2");
  ASSERT_EQ(call.children.size(), 2u);
  EXPECT_EQ(to_string(call.children[1]), "(x + 1)");
  EXPECT_EQ(parsed("f()"), "f()");
  EXPECT_EQ(parsed("Modelica.Math.sin(x)"), "Modelica.Math.sin(x)");
  EXPECT_EQ(parsed("der(a*b)"), "der((a * b))");
}

TEST(Parser, NumberLiterals) {
  EXPECT_EQ(parse_expression("1").number, 1.0);
  EXPECT_EQ(parse_expression("1.5").number, 1.5);
  EXPECT_EQ(parse_expression(".5").number, 0.5);
  EXPECT_EQ(parse_expression("1.").number, 1.0);
  EXPECT_EQ(parse_expression("1e-3").number, 0.001);
  EXPECT_EQ(parse_expression("2.5E+4").number, 25000.0);
  EXPECT_EQ(parse_expression("3e2").number, 300.0);
  EXPECT_EQ(parse_expression("1.5").kind, Ast::Kind::Number);
  EXPECT_EQ(parsed("0.25"), "0.25");
}

TEST(Parser, Booleans) {
  const Ast t = parse_expression("true");
  EXPECT_EQ(t.kind, Ast::Kind::Boolean);
  EXPECT_EQ(t.number, 1.0);
  EXPECT_EQ(parse_expression("false").number, 0.0);
}

TEST(Parser, NodesCarryTheColumnOfTheirToken) {
  const EquationAst eq = parse_equation("J*der(w) = a.tau + b.tau");
  EXPECT_EQ(eq.lhs.column, 2);                      // '*'
  EXPECT_EQ(eq.lhs.children[1].column, 3);          // der
  EXPECT_EQ(eq.lhs.children[1].children[0].column, 7);  // w
  EXPECT_EQ(eq.rhs.column, 18);                     // '+'
  EXPECT_EQ(eq.rhs.children[1].column, 20);         // b.tau
}

TEST(Parser, Equations) {
  const EquationAst inertia = parse_equation("J*der(w) = a.tau + b.tau");
  EXPECT_EQ(to_string(inertia.lhs), "(J * der(w))");
  EXPECT_EQ(to_string(inertia.rhs), "(a.tau + b.tau)");

  const EquationAst step = parse_equation("y = if time < t0 then 0 else h");
  EXPECT_EQ(to_string(step.lhs), "y");
  EXPECT_EQ(to_string(step.rhs), "(if (time < t0) then 0 else h)");

  // '==' is a relation, not a second '='.
  EXPECT_EQ(to_string(parse_equation("a = b == c").rhs), "(b == c)");
}

TEST(Parser, CollectNamesSkipsFunctionsAndTableNamesAndDuplicates) {
  const EquationAst eq = parse_equation("x = a.w + sin(b) * a.w + der(c[1].v) + table1(tab, time)");
  std::vector<std::string> names = {"b"};
  collect_names(eq.lhs, names);
  collect_names(eq.rhs, names);
  EXPECT_EQ(names, (std::vector<std::string>{"b", "x", "a.w", "c[1].v", "time"}));
}

TEST(ParserErrors, UnclosedParenthesisIsReportedAtTheEnd) {
  expect_equation_error("x = (a + b", "unexpected end of equation, expected ')'", 11);
}

TEST(ParserErrors, UnknownCharacters) {
  expect_equation_error("x = a $ b", "unknown character '$'", 7);
  expect_equation_error("x = a ! b", "unknown character '!'", 7);
  expect_equation_error("x = \xC2\xB5", "unknown character '\xC2\xB5'", 5);  // µ
}

TEST(ParserErrors, MissingOperands) {
  expect_equation_error("x = a + ", "unexpected end of equation", 9);
  expect_equation_error("", "unexpected end of equation", 1);
  expect_equation_error("x = f(a, )", "expected an expression but found ')'", 10);
  expect_equation_error("x = then", "expected an expression but found 'then'", 5);
}

TEST(ParserErrors, TrailingTokens) {
  expect_equation_error("x = (a + b))", "expected end of equation but found ')'", 12);
  expect_equation_error("x = a < b < c", "expected end of equation but found '<'", 11);
  expect_error([] { parse_expression("a = b"); }, "expected end of expression but found '='", 3);
}

TEST(ParserErrors, EquationNeedsExactlyOneEquals) {
  expect_equation_error("x + y", "unexpected end of equation, expected '='", 6);
  expect_equation_error("x = y = z", "an equation has exactly one '='; use '==' to compare", 7);
}

TEST(ParserErrors, MalformedNumbers) {
  expect_equation_error("x = 2x", "malformed number '2x'", 5);
  expect_equation_error("x = 1e+", "malformed number '1e+'", 5);
  expect_equation_error("x = 1.2.3", "malformed number '1.2.3'", 5);
  expect_equation_error("x = 1e999", "number out of range '1e999'", 5);
}

TEST(ParserErrors, MalformedNames) {
  expect_equation_error("x = a[b]", "expected an integer index but found 'b'", 7);
  expect_equation_error("x = a[1.5]", "expected an integer index but found '1.5'", 7);
  expect_equation_error("x = a[1", "unexpected end of equation, expected ']'", 8);
  expect_equation_error("x = a.(b)", "expected a name after '.' but found '('", 7);
  expect_equation_error("x = a. ", "expected a name after '.' but found end of equation", 8);
}

TEST(ParserErrors, IfExpressions) {
  expect_equation_error("x = 1 + if c then 1 else 2",
                        "an if-expression inside a larger expression must be in parentheses", 9);
  expect_equation_error("x = if c then 1", "unexpected end of equation, expected 'else'", 16);
  expect_equation_error("x = if c 1 else 2", "expected 'then' but found '1'", 10);
}

TEST(ParserErrors, CallArguments) {
  expect_equation_error("x = f(a b)", "expected ')' but found 'b'", 9);
}

}  // namespace
}  // namespace lever
