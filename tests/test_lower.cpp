#include "core/lower.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "core/parser.hpp"

namespace lever {
namespace {

// Variables a, b, w, capacitor[1].v; the derivative of variable v is variable kDerOffset + v;
// J is a parameter (a constant). Each test sets the values it needs.
constexpr VarId kDerOffset = 100;

class LowerTest : public ::testing::Test {
 protected:
  LowerTest() {
    ctx.resolve_name = [this](const std::string& name, int column) -> ExprId {
      if (name == "J") return pool.constant(2.0);
      const auto found = variables.find(name);
      if (found == variables.end()) throw InputError("unknown name '" + name + "'", SourceLoc{"", 0, column});
      return pool.variable(found->second);
    };
    ctx.der_of = [this](VarId v) { return pool.variable(kDerOffset + v); };
  }

  double value_of(const std::string& text, double t = 0.0, const TableEval& tables = {}) {
    const ExprId e = lower(parse_expression(text), pool, ctx);
    return pool.evaluate(e, [this](VarId v) { return values.at(v); }, t, tables);
  }

  // Lowering `text` must throw an InputError with exactly this message and column.
  void expect_error(const std::string& text, const std::string& message, int column) {
    SCOPED_TRACE(text);
    const Ast ast = parse_expression(text);
    try {
      lower(ast, pool, ctx);
      ADD_FAILURE() << "no error, expected: " << message;
    } catch (const InputError& error) {
      EXPECT_EQ(error.what(), message);
      EXPECT_EQ(error.where().column, column);
    }
  }

  ExprPool pool;
  LowerContext ctx;
  std::map<std::string, VarId> variables = {{"a", 0}, {"b", 1}, {"w", 2}, {"capacitor[1].v", 3}};
  std::map<VarId, double> values;
};

TEST_F(LowerTest, ArithmeticFollowsPrecedence) {
  EXPECT_DOUBLE_EQ(value_of("2 + 3*4^2 - 8/2"), 46.0);
  EXPECT_DOUBLE_EQ(value_of("-2^2"), -4.0);
  EXPECT_DOUBLE_EQ(value_of("2^-1"), 0.5);
  EXPECT_DOUBLE_EQ(value_of("2^3^2"), 512.0);
  EXPECT_DOUBLE_EQ(value_of("10 - 4 - 3"), 3.0);
  EXPECT_DOUBLE_EQ(value_of("64/4/2"), 8.0);
  EXPECT_DOUBLE_EQ(value_of("(1 + 2)*3"), 9.0);
}

TEST_F(LowerTest, NamesResolveThroughTheContext) {
  values = {{0, 2.0}, {1, 3.0}, {2, 5.0}, {3, 7.0}};
  EXPECT_DOUBLE_EQ(value_of("a*b + w"), 11.0);
  EXPECT_DOUBLE_EQ(value_of("J*capacitor[1].v"), 14.0);
  EXPECT_EQ(lower(parse_expression("a"), pool, ctx), pool.variable(0));
}

TEST_F(LowerTest, BuiltinNamesAndConstants) {
  EXPECT_EQ(lower(parse_expression("time"), pool, ctx), pool.time());
  EXPECT_DOUBLE_EQ(value_of("2*time", 1.25), 2.5);
  EXPECT_DOUBLE_EQ(value_of("pi"), std::numbers::pi);
  EXPECT_DOUBLE_EQ(value_of("true"), 1.0);
  EXPECT_DOUBLE_EQ(value_of("false"), 0.0);
  EXPECT_TRUE(is_builtin_name("time"));
  EXPECT_TRUE(is_builtin_name("pi"));
  EXPECT_FALSE(is_builtin_name("a"));
}

TEST_F(LowerTest, DerOfAProductIsTheProductRule) {
  // a = 2, b = 3, der(a) = 7, der(b) = 11: der(a*b) = 7*3 + 2*11.
  values = {{0, 2.0}, {1, 3.0}, {kDerOffset + 0, 7.0}, {kDerOffset + 1, 11.0}};
  EXPECT_DOUBLE_EQ(value_of("der(a*b)"), 43.0);
  EXPECT_DOUBLE_EQ(value_of("der(a)"), 7.0);
}

TEST_F(LowerTest, DerOfParametersAndTime) {
  values = {{2, 5.0}, {kDerOffset + 2, 13.0}};
  EXPECT_DOUBLE_EQ(value_of("der(J*w)"), 26.0);
  EXPECT_TRUE(pool.is_constant(lower(parse_expression("der(J)"), pool, ctx), 0.0));
  EXPECT_DOUBLE_EQ(value_of("der(sin(time))", 0.3), std::cos(0.3));
}

TEST_F(LowerTest, EquationIsLhsMinusRhs) {
  // J*der(w) - (a + b) with J = 2, der(w) = 13, a = 2, b = 3.
  values = {{0, 2.0}, {1, 3.0}, {2, 5.0}, {kDerOffset + 2, 13.0}};
  const ExprId residual = lower_equation(parse_equation("J*der(w) = a + b"), pool, ctx);
  EXPECT_DOUBLE_EQ(pool.evaluate(residual, [this](VarId v) { return values.at(v); }, 0.0), 21.0);
}

TEST_F(LowerTest, IfElseifChains) {
  const std::string sign_of_a = "if a < 0 then -1 elseif a > 0 then 1 else 0";
  values = {{0, -3.0}};
  EXPECT_DOUBLE_EQ(value_of(sign_of_a), -1.0);
  values = {{0, 0.0}};
  EXPECT_DOUBLE_EQ(value_of(sign_of_a), 0.0);
  values = {{0, 4.0}};
  EXPECT_DOUBLE_EQ(value_of(sign_of_a), 1.0);
  EXPECT_DOUBLE_EQ(value_of("if time < 1 then 5 else 6", 0.5), 5.0);
  EXPECT_DOUBLE_EQ(value_of("if time < 1 then 5 else 6", 1.5), 6.0);
}

TEST_F(LowerTest, RelationsAndLogic) {
  values = {{0, 2.0}, {1, 3.0}};
  EXPECT_DOUBLE_EQ(value_of("a < b"), 1.0);
  EXPECT_DOUBLE_EQ(value_of("b < a"), 0.0);
  EXPECT_DOUBLE_EQ(value_of("a <= 2"), 1.0);
  EXPECT_DOUBLE_EQ(value_of("a > b"), 0.0);
  EXPECT_DOUBLE_EQ(value_of("b >= 3"), 1.0);
  EXPECT_DOUBLE_EQ(value_of("a == 2"), 1.0);
  EXPECT_DOUBLE_EQ(value_of("a <> 2"), 0.0);
  EXPECT_DOUBLE_EQ(value_of("a != b"), 1.0);
  EXPECT_DOUBLE_EQ(value_of("a < b and b < a"), 0.0);
  EXPECT_DOUBLE_EQ(value_of("a < b and not b < a"), 1.0);
  EXPECT_DOUBLE_EQ(value_of("b < a or a == 2"), 1.0);
  EXPECT_DOUBLE_EQ(value_of("not a < b"), 0.0);
}

TEST_F(LowerTest, ElementaryFunctions) {
  values = {{0, 0.5}, {1, -2.0}};
  EXPECT_DOUBLE_EQ(value_of("sin(a)"), std::sin(0.5));
  EXPECT_DOUBLE_EQ(value_of("exp(a) + log(4)"), std::exp(0.5) + std::log(4.0));
  EXPECT_DOUBLE_EQ(value_of("sqrt(16)"), 4.0);
  EXPECT_DOUBLE_EQ(value_of("abs(b)*sign(b)"), -2.0);
  EXPECT_DOUBLE_EQ(value_of("atan2(b, a)"), std::atan2(-2.0, 0.5));
  EXPECT_DOUBLE_EQ(value_of("max(a, b) - min(a, b)"), 2.5);
  EXPECT_DOUBLE_EQ(value_of("noEvent(3*a)"), 1.5);
}

TEST_F(LowerTest, Table1LooksUpTheTableByName) {
  std::string table_name;
  int table_column = 0;
  ctx.resolve_table = [&](const std::string& name, int column) -> std::uint32_t {
    table_name = name;
    table_column = column;
    return 4;
  };
  // Encodes table index, derivative order and argument, so all three are checked at once.
  const TableEval tables = [](std::uint32_t table, int order, double x) { return 1000.0 * table + 100.0 * order + x; };
  values = {{0, 2.0}};
  EXPECT_DOUBLE_EQ(value_of("table1(efficiency, 2*a)", 0.0, tables), 4004.0);
  EXPECT_EQ(table_name, "efficiency");
  EXPECT_EQ(table_column, 8);
}

TEST_F(LowerTest, PreResolvesTheNamedVariable) {
  std::string pre_name;
  int pre_column = 0;
  ctx.resolve_pre = [&](const std::string& name, int column) {
    pre_name = name;
    pre_column = column;
    return pool.variable(50);
  };
  values = {{0, 1.0}, {50, 8.0}};
  EXPECT_DOUBLE_EQ(value_of("a + pre(capacitor[1].v)"), 9.0);
  EXPECT_EQ(pre_name, "capacitor[1].v");
  EXPECT_EQ(pre_column, 9);
}

TEST_F(LowerTest, UnknownNamesAreReportedWithTheirColumn) {
  expect_error("a + zz", "unknown name 'zz'", 5);
  expect_error("sin(a) * capacitor[2].v", "unknown name 'capacitor[2].v'", 10);
}

TEST_F(LowerTest, UnknownFunctions) {
  expect_error("a + foo(a)", "unknown function 'foo'", 5);
  expect_error("Modelica.Math.sin(a)", "unknown function 'Modelica.Math.sin'", 1);
}

TEST_F(LowerTest, ArityErrorsAtTheCallsColumn) {
  expect_error("a + sin(a, b)", "sin takes 1 argument, got 2", 5);
  expect_error("atan2(a)", "atan2 takes 2 arguments, got 1", 1);
  expect_error("2*max()", "max takes 2 arguments, got 0", 3);
  expect_error("der(a, b)", "der takes 1 argument, got 2", 1);
  expect_error("noEvent()", "noEvent takes 1 argument, got 0", 1);
  ctx.resolve_table = [](const std::string&, int) -> std::uint32_t { return 0; };
  expect_error("table1(t)", "table1 takes 2 arguments, got 1", 1);
}

TEST_F(LowerTest, BuiltinsMissingFromTheContext) {
  expect_error("a + pre(a)", "pre() is not available here", 5);
  expect_error("table1(t, a)", "table1() is not available here", 1);
  ctx.der_of = nullptr;
  expect_error("1 + der(a)", "der() is not available here", 5);
}

TEST_F(LowerTest, PreAndTable1NeedPlainNames) {
  ctx.resolve_pre = [this](const std::string&, int) { return pool.zero(); };
  ctx.resolve_table = [](const std::string&, int) -> std::uint32_t { return 0; };
  expect_error("pre(a + b)", "pre() needs a variable name but got '(a + b)'", 7);
  expect_error("table1(2, a)", "table1() needs a table name as its first argument but got '2'", 8);
}

}  // namespace
}  // namespace lever
