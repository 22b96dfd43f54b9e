// ExprPool: simplification, hash-consing, derivatives (against finite differences and hand-derived
// forms), substitution, affine decomposition, evaluation, printing, and deep-DAG safety.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/expr.hpp"

namespace lever {
namespace {

constexpr VarId kX = 0, kY = 1, kZ = 2;

class ExprTest : public ::testing::Test {
 protected:
  ExprPool pool;
  ExprId x = pool.variable(kX), y = pool.variable(kY), z = pool.variable(kZ);
  ExprId c(double v) { return pool.constant(v); }

  // A smooth stand-in for table 0: order 0 is sin, so orders 1 and 2 are cos and -sin.
  static double sine_table(std::uint32_t, int order, double s) {
    return order == 0 ? std::sin(s) : (order == 1 ? std::cos(s) : -std::sin(s));
  }

  double eval(ExprId e, double xv, double yv, double zv = 0.0, double t = 0.0) const {
    const double values[] = {xv, yv, zv};
    return pool.evaluate(e, [&](VarId v) { return values[v]; }, t, sine_table);
  }

  std::string text(ExprId e) const {
    return pool.to_string(e, [](VarId v) { return std::string(1, "xyz"[v]); },
                          [](std::uint32_t t) { return "T" + std::to_string(t); });
  }
};

// ------------------------------------------------------------------ simplification

TEST_F(ExprTest, NeutralAndAbsorbingElementsVanish) {
  EXPECT_EQ(pool.add(x, pool.zero()), x);
  EXPECT_EQ(pool.add(pool.zero(), x), x);
  EXPECT_EQ(pool.sub(x, pool.zero()), x);
  EXPECT_EQ(pool.sub(pool.zero(), x), pool.neg(x));
  EXPECT_EQ(pool.sub(x, x), pool.zero());
  EXPECT_EQ(pool.mul(x, pool.one()), x);
  EXPECT_EQ(pool.mul(pool.one(), x), x);
  EXPECT_EQ(pool.mul(x, pool.zero()), pool.zero());
  EXPECT_EQ(pool.mul(pool.zero(), x), pool.zero());
  EXPECT_EQ(pool.div(x, pool.one()), x);
  EXPECT_EQ(pool.div(pool.zero(), x), pool.zero());
  EXPECT_EQ(pool.div(x, x), pool.one());
  EXPECT_EQ(pool.pow(x, pool.zero()), pool.one());
  EXPECT_EQ(pool.pow(x, pool.one()), x);
}

TEST_F(ExprTest, ConstantFactorsAndDivisorsCombine) {
  EXPECT_EQ(pool.mul(c(-1), x), pool.neg(x));
  EXPECT_EQ(pool.mul(x, c(-1)), pool.neg(x));
  EXPECT_EQ(pool.mul(c(2), pool.mul(c(3), x)), pool.mul(c(6), x));
  EXPECT_EQ(pool.mul(pool.mul(x, c(3)), c(2)), pool.mul(c(6), x));
  EXPECT_EQ(pool.div(x, c(4)), pool.mul(c(0.25), x));
}

TEST_F(ExprTest, NegationRules) {
  EXPECT_EQ(pool.neg(pool.neg(x)), x);
  EXPECT_EQ(pool.neg(pool.sub(x, y)), pool.sub(y, x));
  EXPECT_EQ(pool.add(x, pool.neg(y)), pool.sub(x, y));
  EXPECT_EQ(pool.add(pool.neg(y), x), pool.sub(x, y));
  EXPECT_EQ(pool.sub(x, pool.neg(y)), pool.add(x, y));
  EXPECT_EQ(pool.node(pool.neg(x)).op, Op::Neg);
}

TEST_F(ExprTest, CommutativeOperandsHaveOneCanonicalOrder) {
  EXPECT_EQ(pool.add(x, y), pool.add(y, x));
  EXPECT_EQ(pool.mul(x, y), pool.mul(y, x));
  const ExprId sum = pool.add(y, c(5));
  EXPECT_TRUE(pool.is_constant(pool.node(sum).a, 5.0));  // constant first
  EXPECT_EQ(pool.node(pool.mul(z, x)).a, x);              // then the smaller id
  EXPECT_NE(pool.sub(x, y), pool.sub(y, x));              // not commutative
}

TEST_F(ExprTest, EveryOperationFoldsOnConstants) {
  const auto value = [&](ExprId e) {
    EXPECT_TRUE(pool.is_constant(e));
    return pool.node(e).value;
  };
  EXPECT_EQ(value(pool.add(c(2), c(3))), 5.0);
  EXPECT_EQ(value(pool.sub(c(2), c(3))), -1.0);
  EXPECT_EQ(value(pool.mul(c(2), c(3))), 6.0);
  EXPECT_EQ(value(pool.div(c(3), c(4))), 0.75);
  EXPECT_EQ(value(pool.pow(c(2), c(10))), 1024.0);
  EXPECT_EQ(value(pool.neg(c(2))), -2.0);
  EXPECT_EQ(value(pool.call(Fn::Sqrt, c(16))), 4.0);
  EXPECT_EQ(value(pool.call(Fn::Abs, c(-3))), 3.0);
  EXPECT_EQ(value(pool.call(Fn::Sign, c(-3))), -1.0);
  EXPECT_EQ(value(pool.call(Fn::Sign, c(0))), 0.0);
  EXPECT_EQ(value(pool.call(Fn::Floor, c(-1.5))), -2.0);
  EXPECT_EQ(value(pool.call(Fn::Ceil, c(-1.5))), -1.0);
  EXPECT_NEAR(value(pool.call(Fn::Atan2, c(1), c(-1))), 0.75 * std::numbers::pi, 1e-15);
  EXPECT_EQ(value(pool.call(Fn::Min, c(1), c(-1))), -1.0);
  EXPECT_EQ(value(pool.call(Fn::Max, c(1), c(-1))), 1.0);
  EXPECT_EQ(value(pool.relation(Op::Lt, c(1), c(2))), 1.0);
  EXPECT_EQ(value(pool.relation(Op::Ge, c(1), c(2))), 0.0);
  EXPECT_EQ(value(pool.relation(Op::Ne, c(1), c(2))), 1.0);
  EXPECT_EQ(value(pool.relation(Op::Eq, c(2), c(2))), 1.0);
  EXPECT_EQ(value(pool.logical_and(c(1), c(0))), 0.0);
  EXPECT_EQ(value(pool.logical_or(c(1), c(0))), 1.0);
  EXPECT_EQ(value(pool.logical_not(c(0))), 1.0);
  EXPECT_EQ(value(pool.logical_not(c(7))), 0.0);
}

TEST_F(ExprTest, IfWithKnownConditionOrEqualBranchesDisappears) {
  EXPECT_EQ(pool.if_then_else(pool.one(), x, y), x);
  EXPECT_EQ(pool.if_then_else(pool.zero(), x, y), y);
  EXPECT_EQ(pool.if_then_else(pool.relation(Op::Lt, c(1), c(2)), x, y), x);
  EXPECT_EQ(pool.if_then_else(pool.relation(Op::Lt, x, y), z, z), z);
  EXPECT_EQ(pool.node(pool.if_then_else(pool.relation(Op::Lt, x, y), x, y)).op, Op::If);
}

TEST_F(ExprTest, NegativeZeroIsZero) { EXPECT_EQ(c(-0.0), pool.zero()); }

TEST_F(ExprTest, BuildingTheSameExpressionTwiceAddsNoNodes) {
  const auto build = [&] {
    return pool.add(pool.mul(pool.call(Fn::Sin, x), y), pool.div(pool.call(Fn::Exp, pool.time()), c(3)));
  };
  const ExprId first = build();
  const std::size_t size = pool.size();
  EXPECT_EQ(build(), first);
  EXPECT_EQ(pool.size(), size);
  EXPECT_EQ(c(std::nan("")), c(std::nan("")));  // NaN constants are shared too
}

TEST_F(ExprTest, BadBuilderArgumentsAreRejected) {
  EXPECT_THROW(pool.call(Fn::Sin, x, y), std::invalid_argument);
  EXPECT_THROW(pool.call(Fn::Atan2, x), std::invalid_argument);
  EXPECT_THROW(pool.call(Fn::None, x), std::invalid_argument);
  EXPECT_THROW(pool.table(0, 3, x), std::invalid_argument);
  EXPECT_THROW(pool.relation(Op::Add, x, y), std::invalid_argument);
}

TEST(ExprFunctions, NamesArityAndLookupAgree) {
  const std::vector<std::pair<std::string, int>> expected = {
      {"sin", 1},  {"cos", 1},   {"tan", 1},  {"asin", 1},  {"acos", 1}, {"atan", 1},  {"sinh", 1},
      {"cosh", 1}, {"tanh", 1},  {"exp", 1},  {"log", 1},   {"log10", 1}, {"sqrt", 1}, {"abs", 1},
      {"sign", 1}, {"floor", 1}, {"ceil", 1}, {"atan2", 2}, {"min", 2},  {"max", 2}};
  for (const auto& [name, arity] : expected) {
    const auto f = function_by_name(name);
    ASSERT_TRUE(f.has_value()) << name;
    EXPECT_EQ(function_name(*f), name);
    EXPECT_EQ(function_arity(*f), arity) << name;
  }
  EXPECT_FALSE(function_by_name("sine").has_value());
  EXPECT_FALSE(function_by_name("").has_value());
}

// ------------------------------------------------------------------ derivatives

struct DerivativeCase {
  std::string name;
  std::function<ExprId(ExprPool&, ExprId x, ExprId y)> build;
  double lo, hi;  // x and y are sampled from [lo, hi]
};

std::vector<DerivativeCase> derivative_cases() {
  using P = ExprPool;
  const auto unary = [](Fn f, double scale) {
    return [f, scale](P& p, ExprId x, ExprId y) { return p.call(f, p.mul(p.constant(scale), p.mul(x, y))); };
  };
  return {
      {"add", [](P& p, ExprId x, ExprId y) { return p.add(x, p.mul(y, y)); }, -2, 2},
      {"sub", [](P& p, ExprId x, ExprId y) { return p.sub(p.mul(x, x), y); }, -2, 2},
      {"mul", [](P& p, ExprId x, ExprId y) { return p.mul(x, y); }, -2, 2},
      {"div", [](P& p, ExprId x, ExprId y) { return p.div(p.add(x, p.constant(3)), y); }, 0.5, 2},
      {"div_by_constant", [](P& p, ExprId x, ExprId) { return p.div(x, p.constant(7)); }, -2, 2},
      {"pow_constant_exponent", [](P& p, ExprId x, ExprId y) { return p.pow(p.mul(x, y), p.constant(2.5)); }, 0.5, 2},
      {"pow_general", [](P& p, ExprId x, ExprId y) { return p.pow(x, y); }, 0.5, 2},
      {"pow_variable_exponent", [](P& p, ExprId x, ExprId y) { return p.pow(p.constant(3), p.mul(x, y)); }, -1, 1},
      {"neg", [](P& p, ExprId x, ExprId y) { return p.neg(p.mul(x, p.call(Fn::Sin, y))); }, -2, 2},
      {"sin", unary(Fn::Sin, 1), -2, 2},
      {"cos", unary(Fn::Cos, 1), -2, 2},
      {"tan", unary(Fn::Tan, 0.5), -1.5, 1.5},
      {"asin", unary(Fn::Asin, 0.3), -1.5, 1.5},
      {"acos", unary(Fn::Acos, 0.3), -1.5, 1.5},
      {"atan", unary(Fn::Atan, 1), -2, 2},
      {"sinh", unary(Fn::Sinh, 1), -1.5, 1.5},
      {"cosh", unary(Fn::Cosh, 1), -1.5, 1.5},
      {"tanh", unary(Fn::Tanh, 1), -1.5, 1.5},
      {"exp", unary(Fn::Exp, 1), -1.5, 1.5},
      {"log", unary(Fn::Log, 1), 0.5, 2},
      {"log10", unary(Fn::Log10, 1), 0.5, 2},
      {"sqrt", unary(Fn::Sqrt, 1), 0.5, 2},
      {"abs", unary(Fn::Abs, 1), -2, 2},
      {"sign", unary(Fn::Sign, 1), -2, 2},
      {"floor", unary(Fn::Floor, 1), -2, 2},
      {"ceil", unary(Fn::Ceil, 1), -2, 2},
      {"atan2", [](P& p, ExprId x, ExprId y) { return p.call(Fn::Atan2, x, y); }, -2, 2},
      {"min", [](P& p, ExprId x, ExprId y) { return p.call(Fn::Min, p.mul(x, x), y); }, -2, 2},
      {"max", [](P& p, ExprId x, ExprId y) { return p.call(Fn::Max, p.mul(x, x), y); }, -2, 2},
      {"table", [](P& p, ExprId x, ExprId y) { return p.table(0, 0, p.mul(x, y)); }, -2, 2},
      {"table_der", [](P& p, ExprId x, ExprId y) { return p.table(0, 1, p.mul(x, y)); }, -2, 2},
      {"if",
       [](P& p, ExprId x, ExprId y) {
         return p.if_then_else(p.relation(Op::Gt, x, y), p.mul(x, y), p.add(x, p.mul(y, y)));
       },
       -2, 2},
      {"relation", [](P& p, ExprId x, ExprId y) { return p.relation(Op::Le, x, y); }, -2, 2},
      {"logic",
       [](P& p, ExprId x, ExprId y) {
         return p.logical_or(p.logical_and(p.relation(Op::Gt, x, p.zero()), p.relation(Op::Lt, y, p.zero())),
                             p.logical_not(p.relation(Op::Gt, x, y)));
       },
       -2, 2},
  };
}

TEST_F(ExprTest, DerivativesMatchCentralFiniteDifferences) {
  std::mt19937 rng(20240611);
  for (const DerivativeCase& tc : derivative_cases()) {
    const ExprId e = tc.build(pool, x, y);
    const ExprId dx = pool.derivative(e, kX), dy = pool.derivative(e, kY);
    std::uniform_real_distribution<double> sample(tc.lo, tc.hi);
    for (int point = 0; point < 20; ++point) {
      const double xv = sample(rng), yv = sample(rng), h = 1e-6;
      const double fd_x = (eval(e, xv + h, yv) - eval(e, xv - h, yv)) / (2 * h);
      const double fd_y = (eval(e, xv, yv + h) - eval(e, xv, yv - h)) / (2 * h);
      EXPECT_NEAR(eval(dx, xv, yv), fd_x, 1e-6 * (1 + std::fabs(fd_x))) << tc.name << " d/dx at " << xv << ", " << yv;
      EXPECT_NEAR(eval(dy, xv, yv), fd_y, 1e-6 * (1 + std::fabs(fd_y))) << tc.name << " d/dy at " << xv << ", " << yv;
    }
  }
}

TEST_F(ExprTest, DerivativesHaveTheTextbookForm) {
  const ExprId cube = pool.pow(x, c(3));
  EXPECT_EQ(pool.derivative(cube, kX), pool.mul(c(3), pool.pow(x, c(2))));
  EXPECT_EQ(eval(pool.derivative(cube, kX), 2.0, 0.0), 12.0);
  EXPECT_EQ(pool.derivative(pool.mul(x, y), kX), y);
  EXPECT_EQ(pool.derivative(pool.call(Fn::Sin, x), kX), pool.call(Fn::Cos, x));
  EXPECT_EQ(pool.derivative(pool.call(Fn::Abs, x), kX), pool.call(Fn::Sign, x));
  EXPECT_EQ(pool.derivative(pool.table(4, 0, x), kX), pool.table(4, 1, x));
  EXPECT_EQ(pool.derivative(pool.table(4, 1, x), kX), pool.table(4, 2, x));
  EXPECT_EQ(pool.derivative(pool.table(4, 2, x), kX), pool.zero());  // order capped at 2
  EXPECT_EQ(pool.derivative(pool.add(pool.time(), y), kX), pool.zero());
  EXPECT_EQ(pool.derivative(pool.time(), kX), pool.zero());
}

TEST_F(ExprTest, DerivativeIsMemoized) {
  const ExprId e = pool.mul(pool.call(Fn::Exp, pool.mul(x, y)), pool.call(Fn::Log, x));
  const ExprId first = pool.derivative(e, kX);
  const std::size_t size = pool.size();
  EXPECT_EQ(pool.derivative(e, kX), first);
  EXPECT_EQ(pool.size(), size);
}

TEST_F(ExprTest, TimeDerivativeOfSinOfXTimesT) {
  const VarId kDx = 7;
  const ExprId e = pool.call(Fn::Sin, pool.mul(x, pool.time()));
  const ExprId de = pool.time_derivative(e, [&](VarId v) { return pool.variable(v == kX ? kDx : 99); });
  // d/dt sin(x t) = cos(x t) * (der(x) t + x)
  const double xv = 0.7, dxv = 1.3, t = 2.0;
  const double expected = std::cos(xv * t) * (dxv * t + xv);
  const double got = pool.evaluate(de, [&](VarId v) { return v == kX ? xv : v == kDx ? dxv : NAN; }, t);
  EXPECT_NEAR(got, expected, 1e-14);
  EXPECT_EQ(pool.variables(de), (std::vector<VarId>{kX, kDx}));
}

TEST_F(ExprTest, TimeDerivativeOfTimeIsOneAndOfAVariableIsItsDerivative) {
  const ExprId dx = pool.variable(10);
  const auto der_of = [&](VarId v) { return v == kX ? dx : pool.variable(100 + v); };
  EXPECT_EQ(pool.time_derivative(pool.time(), der_of), pool.one());
  EXPECT_EQ(pool.time_derivative(x, der_of), dx);
  EXPECT_EQ(pool.time_derivative(c(5), der_of), pool.zero());
}

// ------------------------------------------------------------------ rewriting

TEST_F(ExprTest, SubstituteRebuildsThroughTheSimplifyingBuilders) {
  const ExprId e = pool.add(pool.mul(x, y), z);
  const auto x_to = [&](ExprId replacement) {
    return [=](VarId v) -> std::optional<ExprId> {
      if (v == kX) return replacement;
      return std::nullopt;
    };
  };
  EXPECT_EQ(pool.substitute(e, x_to(pool.zero())), z);
  EXPECT_EQ(pool.substitute(e, x_to(c(2))), pool.add(pool.mul(c(2), y), z));
  EXPECT_EQ(pool.substitute(e, x_to(x)), e);
  EXPECT_EQ(pool.substitute(e, [](VarId) { return std::nullopt; }), e);
  // x -> y + 1 in x*y + z at y = 2, z = 3: (2 + 1)*2 + 3 = 9
  const ExprId replaced = pool.substitute(e, x_to(pool.add(y, pool.one())));
  EXPECT_EQ(eval(replaced, 100.0, 2.0, 3.0), 9.0);
  EXPECT_FALSE(pool.depends_on(replaced, kX));
}

TEST_F(ExprTest, LinearInSplitsAffineExpressions) {
  const auto split = pool.linear_in(pool.add(pool.mul(c(3), x), y), kX);
  ASSERT_TRUE(split.has_value());
  EXPECT_EQ(split->first, c(3));
  EXPECT_EQ(split->second, y);

  EXPECT_FALSE(pool.linear_in(pool.mul(x, x), kX).has_value());
  EXPECT_FALSE(pool.linear_in(pool.call(Fn::Floor, x), kX).has_value());  // derivative 0, yet not affine
  EXPECT_FALSE(pool.linear_in(pool.if_then_else(pool.relation(Op::Gt, x, c(0)), y, z), kX).has_value());
  EXPECT_FALSE(pool.linear_in(pool.div(y, x), kX).has_value());

  // (x*y - sin(z))/z + 2: coefficient y/z, rest 2 - sin(z)/z
  const ExprId e = pool.add(pool.div(pool.sub(pool.mul(x, y), pool.call(Fn::Sin, z)), z), c(2));
  const auto parts = pool.linear_in(e, kX);
  ASSERT_TRUE(parts.has_value());
  EXPECT_FALSE(pool.depends_on(parts->first, kX));
  EXPECT_FALSE(pool.depends_on(parts->second, kX));
  EXPECT_DOUBLE_EQ(eval(parts->first, 0, 3.0, 1.5), 3.0 / 1.5);
  EXPECT_DOUBLE_EQ(eval(parts->second, 0, 3.0, 1.5), 2.0 - std::sin(1.5) / 1.5);

  const auto free = pool.linear_in(pool.mul(y, z), kX);
  ASSERT_TRUE(free.has_value());
  EXPECT_EQ(free->first, pool.zero());
  EXPECT_EQ(free->second, pool.mul(y, z));
}

TEST_F(ExprTest, LinearInAcceptsIfWithConditionFreeOfTheVariable) {
  const ExprId e = pool.if_then_else(pool.relation(Op::Gt, y, c(0)), pool.mul(c(2), x), pool.neg(x));
  const auto parts = pool.linear_in(e, kX);
  ASSERT_TRUE(parts.has_value());
  EXPECT_EQ(eval(parts->first, 0, 1.0), 2.0);
  EXPECT_EQ(eval(parts->first, 0, -1.0), -1.0);
  EXPECT_EQ(parts->second, pool.zero());
}

// ------------------------------------------------------------------ inspection

TEST_F(ExprTest, VariablesAreSortedAndUnique) {
  const ExprId e = pool.add(pool.mul(z, x), pool.call(Fn::Sin, pool.add(x, pool.variable(40))));
  EXPECT_EQ(pool.variables(e), (std::vector<VarId>{kX, kZ, 40}));
  EXPECT_TRUE(pool.depends_on(e, kZ));
  EXPECT_FALSE(pool.depends_on(e, kY));
  EXPECT_FALSE(pool.depends_on_time(e));
  EXPECT_TRUE(pool.depends_on_time(pool.mul(e, pool.time())));
  EXPECT_TRUE(pool.variables(c(1)).empty());
}

// ------------------------------------------------------------------ evaluation

TEST_F(ExprTest, EvaluateMatchesHandComputedValues) {
  // (x + 2)*y/4 - sin(t) at x = 1, y = 2, t = 0.5
  const ExprId e = pool.sub(pool.div(pool.mul(pool.add(x, c(2)), y), c(4)), pool.call(Fn::Sin, pool.time()));
  EXPECT_NEAR(eval(e, 1, 2, 0, 0.5), 1.5 - 0.479425538604203, 1e-15);
  EXPECT_EQ(eval(pool.relation(Op::Lt, x, y), 1, 2), 1.0);
  EXPECT_EQ(eval(pool.relation(Op::Lt, x, y), 2, 1), 0.0);
  EXPECT_EQ(eval(pool.pow(x, y), 2, 10), 1024.0);
  EXPECT_EQ(eval(pool.table(0, 1, x), 0, 0), 1.0);  // cos(0)
}

TEST_F(ExprTest, EvaluateComputesOnlyTheChosenBranch) {
  const ExprId sqrt_if_positive = pool.if_then_else(pool.relation(Op::Gt, x, c(0)), pool.call(Fn::Sqrt, x), c(-1));
  EXPECT_EQ(eval(sqrt_if_positive, 4, 0), 2.0);
  EXPECT_EQ(eval(sqrt_if_positive, -4, 0), -1.0);
  int table_calls = 0;
  const ExprId guarded = pool.if_then_else(pool.relation(Op::Gt, x, c(0)), pool.table(3, 0, x), c(5));
  const double v = pool.evaluate(guarded, [](VarId) { return -1.0; }, 0, [&](std::uint32_t, int, double) {
    ++table_calls;
    return 0.0;
  });
  EXPECT_EQ(v, 5.0);
  EXPECT_EQ(table_calls, 0);
}

TEST_F(ExprTest, EvaluatingATableWithoutEvaluatorNamesTheTable) {
  try {
    pool.evaluate(pool.table(3, 0, x), [](VarId) { return 0.0; }, 0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("table 3"), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------------ printing

TEST_F(ExprTest, ToStringUsesMinimalParentheses) {
  EXPECT_EQ(text(c(0.1)), "0.1");
  EXPECT_EQ(text(c(-2.5)), "-2.5");
  EXPECT_EQ(text(c(1e300)), "1e+300");
  EXPECT_EQ(text(pool.add(pool.mul(c(2), x), c(1))), "1 + 2*x");
  EXPECT_EQ(text(pool.mul(pool.add(x, y), z)), "z*(x + y)");  // z is older than x + y
  EXPECT_EQ(text(pool.sub(x, pool.add(y, z))), "x - (y + z)");
  EXPECT_EQ(text(pool.sub(pool.add(x, y), z)), "x + y - z");
  EXPECT_EQ(text(pool.div(x, pool.mul(y, z))), "x/(y*z)");
  EXPECT_EQ(text(pool.mul(c(-2), x)), "(-2)*x");
  EXPECT_EQ(text(pool.neg(pool.add(x, y))), "-(x + y)");
  EXPECT_EQ(text(pool.neg(pool.mul(x, y))), "-x*y");
  EXPECT_EQ(text(pool.pow(pool.neg(x), c(2))), "(-x)^2");
  EXPECT_EQ(text(pool.pow(pool.pow(x, y), z)), "(x^y)^z");
  EXPECT_EQ(text(pool.pow(x, c(-1))), "x^(-1)");
  EXPECT_EQ(text(pool.call(Fn::Atan2, y, pool.time())), "atan2(y, time)");
  EXPECT_EQ(text(pool.table(2, 0, x)), "table1(T2, x)");
  EXPECT_EQ(text(pool.table(2, 1, x)), "table1_der(T2, x)");
}

TEST_F(ExprTest, ToStringPrintsConditionsInModelicaSyntax) {
  const ExprId positive = pool.relation(Op::Gt, x, c(0));
  const ExprId small = pool.relation(Op::Le, pool.add(x, y), c(1));
  EXPECT_EQ(text(pool.if_then_else(positive, x, pool.neg(x))), "if x > 0 then x else -x");
  EXPECT_EQ(text(pool.relation(Op::Ne, x, y)), "x <> y");
  EXPECT_EQ(text(pool.relation(Op::Eq, x, y)), "x == y");
  EXPECT_EQ(text(pool.logical_and(positive, pool.logical_not(small))), "x > 0 and not x + y <= 1");
  EXPECT_EQ(text(pool.logical_and(pool.logical_or(positive, small), positive)), "(x > 0 or x + y <= 1) and x > 0");
  EXPECT_EQ(text(pool.add(pool.if_then_else(positive, x, y), z)), "z + (if x > 0 then x else y)");
}

// ------------------------------------------------------------------ deep DAGs

TEST(ExprDeep, ChainOf100000AdditionsIsHandledWithoutRecursion) {
  constexpr VarId n = 100000;
  ExprPool pool;
  ExprId sum = pool.zero();
  for (VarId v = 0; v < n; ++v) sum = pool.add(sum, pool.variable(v));

  EXPECT_EQ(pool.derivative(sum, 0), pool.one());
  EXPECT_EQ(pool.derivative(sum, n - 1), pool.one());
  EXPECT_EQ(pool.derivative(sum, n), pool.zero());
  EXPECT_EQ(pool.variables(sum).size(), n);
  EXPECT_TRUE(pool.depends_on(sum, 0));
  // sum of v for v < n = n(n-1)/2
  EXPECT_EQ(pool.evaluate(sum, [](VarId v) { return double(v); }, 0), double(n) * (n - 1) / 2);
  const ExprId ones = pool.substitute(sum, [&](VarId) { return std::optional<ExprId>(pool.one()); });
  EXPECT_TRUE(pool.is_constant(ones, double(n)));
  const ExprId dt = pool.time_derivative(sum, [&](VarId) { return pool.one(); });
  EXPECT_TRUE(pool.is_constant(dt, double(n)));
  const auto parts = pool.linear_in(sum, 0);
  ASSERT_TRUE(parts.has_value());
  EXPECT_EQ(parts->first, pool.one());
  const std::string printed = pool.to_string(sum, [](VarId) { return "v"; });
  EXPECT_EQ(printed.size(), n + 3 * (n - 1));  // "v + v + ... + v"
}

TEST(ExprDeep, NestedFunctionChainDifferentiatesByTheChainRule) {
  constexpr int depth = 100000;
  ExprPool pool;
  ExprId e = pool.variable(0);
  for (int k = 0; k < depth; ++k) e = pool.call(Fn::Sin, e);
  // d/dx sin^n(x) = product over k of cos(s_k), s_0 = x, s_{k+1} = sin(s_k)
  const double x = 1.0;
  double s = x, product = 1.0;
  for (int k = 0; k < depth; ++k) {
    product *= std::cos(s);
    s = std::sin(s);
  }
  const auto at_x = [&](VarId) { return x; };
  EXPECT_NEAR(pool.evaluate(e, at_x, 0), s, 1e-15);
  EXPECT_NEAR(pool.evaluate(pool.derivative(e, 0), at_x, 0), product, 1e-12 * std::fabs(product));
}

}  // namespace
}  // namespace lever
