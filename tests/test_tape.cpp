// Tape: agreement with the reference evaluator, hand-computed values, selection without NaN
// leakage, tables, instruction counts, deep chains, and rejection of bad inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/expr.hpp"
#include "core/table.hpp"
#include "core/tape.hpp"

namespace lever {
namespace {

constexpr VarId kVars = 3;  // random expressions use variables 0, 1, 2

// A random expression over variables 0..2 and time, using every operation except tables.
ExprId random_expression(ExprPool& pool, std::mt19937& rng, int depth) {
  std::uniform_int_distribution<int> pick(0, 99);
  const auto sub_expression = [&] { return random_expression(pool, rng, depth - 1); };
  if (depth == 0 || pick(rng) < 15) {
    const int leaf = pick(rng) % 3;
    if (leaf == 0) return pool.variable(static_cast<VarId>(pick(rng) % kVars));
    if (leaf == 1) return pool.time();
    return pool.constant(std::uniform_real_distribution<double>(-2, 2)(rng));
  }
  static constexpr Fn kUnary[] = {Fn::Sin, Fn::Cos, Fn::Tan, Fn::Asin, Fn::Acos, Fn::Atan, Fn::Sinh,
                                  Fn::Cosh, Fn::Tanh, Fn::Exp, Fn::Log, Fn::Log10, Fn::Sqrt, Fn::Abs,
                                  Fn::Sign, Fn::Floor, Fn::Ceil};
  static constexpr Fn kBinary[] = {Fn::Atan2, Fn::Min, Fn::Max};
  static constexpr Op kRelations[] = {Op::Lt, Op::Le, Op::Gt, Op::Ge, Op::Eq, Op::Ne};
  const ExprId a = sub_expression(), b = sub_expression();
  switch (pick(rng) % 14) {
    case 0: return pool.add(a, b);
    case 1: return pool.sub(a, b);
    case 2: return pool.mul(a, b);
    case 3: return pool.div(a, b);
    case 4: return pool.pow(a, b);
    case 5: return pool.neg(a);
    case 6: return pool.call(kUnary[pick(rng) % std::size(kUnary)], a);
    case 7: return pool.call(kBinary[pick(rng) % std::size(kBinary)], a, b);
    case 8: return pool.relation(kRelations[pick(rng) % std::size(kRelations)], a, b);
    case 9: return pool.logical_and(pool.relation(Op::Gt, a, b), pool.relation(Op::Lt, b, sub_expression()));
    case 10: return pool.logical_or(pool.relation(Op::Gt, a, b), pool.relation(Op::Lt, b, sub_expression()));
    case 11: return pool.logical_not(pool.relation(Op::Ge, a, b));
    default: return pool.if_then_else(pool.relation(Op::Gt, a, b), b, sub_expression());
  }
}

// Same value, with NaN equal to NaN (both evaluators must fail in the same places).
void expect_same(double tape, double reference, const std::string& what) {
  if (std::isnan(reference)) {
    EXPECT_TRUE(std::isnan(tape)) << what << ": tape " << tape << ", reference NaN";
  } else {
    EXPECT_EQ(tape, reference) << what;
  }
}

std::string error_of(const std::function<void()>& build) {
  try {
    build();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Tape, AgreesWithTheReferenceEvaluatorOnRandomExpressions) {
  ExprPool pool;
  std::mt19937 rng(7);
  std::vector<ExprId> outputs;
  for (int i = 0; i < 200; ++i) outputs.push_back(random_expression(pool, rng, 5));
  const std::vector<VarId> inputs = {2, 0, 1};  // deliberately not in id order
  const Tape tape(pool, inputs, outputs);

  std::uniform_real_distribution<double> sample(-2, 2);
  std::vector<double> out(outputs.size());
  for (int point = 0; point < 50; ++point) {
    double values[kVars];
    for (double& v : values) v = sample(rng);
    const double in[] = {values[2], values[0], values[1]};
    const double t = sample(rng);
    tape.evaluate(t, in, out.data());
    for (std::size_t i = 0; i < outputs.size(); ++i) {
      const double reference = pool.evaluate(outputs[i], [&](VarId v) { return values[v]; }, t);
      expect_same(out[i], reference, "output " + std::to_string(i) + " at point " + std::to_string(point));
    }
  }
}

TEST(Tape, ComputesHandCheckedValuesInInputOrder) {
  ExprPool pool;
  const ExprId x = pool.variable(10), y = pool.variable(20);
  const Tape tape(pool, {20, 10},
                  {pool.add(pool.mul(x, y), pool.one()), pool.call(Fn::Sin, pool.time()), x, pool.constant(4.5)});
  const double in[] = {3.0, 2.0};  // y = 3, x = 2
  double out[4];
  tape.evaluate(0.5, in, out);
  EXPECT_EQ(out[0], 7.0);
  EXPECT_EQ(out[1], std::sin(0.5));
  EXPECT_EQ(out[2], 2.0);
  EXPECT_EQ(out[3], 4.5);
  const double again[] = {-1.0, 5.0};  // a second evaluation overwrites the workspace
  tape.evaluate(0.0, again, out);
  EXPECT_EQ(out[0], -4.0);
  EXPECT_EQ(out[1], 0.0);
}

TEST(Tape, SelectReturnsTheChosenBranchExactly) {
  ExprPool pool;
  const ExprId x = pool.variable(0);
  const ExprId positive = pool.relation(Op::Gt, x, pool.zero());
  const ExprId guarded_sqrt = pool.if_then_else(positive, pool.call(Fn::Sqrt, x), pool.constant(-1));
  const ExprId guarded_log = pool.if_then_else(positive, pool.call(Fn::Log, x), pool.constant(0.25));
  const Tape tape(pool, {0}, {guarded_sqrt, guarded_log});
  double out[2];
  const double negative[] = {-4.0};
  tape.evaluate(0, negative, out);  // sqrt(-4) is NaN in the branch not taken
  EXPECT_EQ(out[0], -1.0);
  EXPECT_EQ(out[1], 0.25);
  const double at_zero[] = {0.0};  // log(0) = -inf in the branch not taken
  tape.evaluate(0, at_zero, out);
  EXPECT_EQ(out[1], 0.25);
  const double four[] = {4.0};
  tape.evaluate(0, four, out);
  EXPECT_EQ(out[0], 2.0);
}

TEST(Tape, EvaluatesTablesAndTheirDerivatives) {
  const Table1D table({0.0, 1.0, 2.0}, {0.0, 10.0, 40.0});  // slopes 10 and 30
  ExprPool pool;
  const ExprId x = pool.variable(0);
  const Tape tape(pool, {0}, {pool.table(1, 0, x), pool.table(1, 1, x), pool.table(1, 2, x)}, {nullptr, &table});
  double out[3];
  const double in[] = {1.5};
  tape.evaluate(0, in, out);
  EXPECT_DOUBLE_EQ(out[0], 25.0);
  EXPECT_DOUBLE_EQ(out[1], 30.0);
  EXPECT_DOUBLE_EQ(out[2], 0.0);
}

TEST(Tape, CountsOnlyInstructionsReachableFromTheOutputs) {
  ExprPool pool;
  const ExprId x = pool.variable(0), y = pool.variable(1);
  pool.call(Fn::Exp, pool.add(x, pool.constant(3)));  // in the pool but not an output
  const ExprId product = pool.mul(x, y);
  const ExprId e = pool.add(product, pool.call(Fn::Sin, product));  // product shared: mul, sin, add
  EXPECT_EQ(Tape(pool, {0, 1}, {e}).instruction_count(), 3u);
  EXPECT_EQ(Tape(pool, {0, 1}, {e, product}).instruction_count(), 3u);
  EXPECT_EQ(Tape(pool, {0}, {x, pool.constant(2)}).instruction_count(), 0u);
  EXPECT_EQ(Tape(pool, {}, {}).instruction_count(), 0u);
}

TEST(Tape, RejectsAVariableThatIsNotAnInput) {
  ExprPool pool;
  const ExprId e = pool.mul(pool.variable(0), pool.variable(7));
  const std::string message = error_of([&] { Tape(pool, {0}, {e}); });
  EXPECT_NE(message.find("variable 7"), std::string::npos) << message;
}

TEST(Tape, RejectsDuplicateInputsAndMissingTables) {
  ExprPool pool;
  const ExprId x = pool.variable(0);
  EXPECT_NE(error_of([&] { Tape(pool, {0, 0}, {x}); }).find("variable 0"), std::string::npos);
  EXPECT_NE(error_of([&] { Tape(pool, {0}, {pool.table(2, 0, x)}); }).find("table 2"), std::string::npos);
  EXPECT_NE(error_of([&] { Tape(pool, {0}, {static_cast<ExprId>(pool.size())}); }).find("not in the pool"),
            std::string::npos);
}

TEST(Tape, HandlesAChainOf100000Additions) {
  constexpr VarId n = 100000;
  ExprPool pool;
  ExprId sum = pool.zero();
  std::vector<VarId> inputs;
  for (VarId v = 0; v < n; ++v) {
    sum = pool.add(sum, pool.variable(v));
    inputs.push_back(v);
  }
  const Tape tape(pool, inputs, {sum});
  EXPECT_EQ(tape.instruction_count(), n - 1);
  std::vector<double> in(n);
  for (VarId v = 0; v < n; ++v) in[v] = v;
  double out = 0;
  tape.evaluate(0, in.data(), &out);
  EXPECT_EQ(out, double(n) * (n - 1) / 2);
}

}  // namespace
}  // namespace lever
