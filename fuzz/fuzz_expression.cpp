// The equation language: parse, print, lower into the expression DAG and differentiate.
#include "core/lower.hpp"
#include "core/parser.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return lever::fuzz::expecting_lever_errors([&] {
    const lever::EquationAst eq = lever::parse_equation(lever::fuzz::as_text(data, size));
    (void)lever::to_string(eq.lhs);
    lever::ExprPool pool;
    lever::LowerContext ctx;
    ctx.resolve_name = [&](const std::string& name, int) { return pool.variable(static_cast<lever::VarId>(name.size() % 4)); };
    ctx.der_of = [&](lever::VarId v) { return pool.variable(v + 4); };
    const lever::ExprId e = lower_equation(eq, pool, ctx);
    const lever::ExprId d = pool.derivative(e, 0);
    (void)pool.to_string(d, [](lever::VarId v) { return "x" + std::to_string(v); });
  });
}
