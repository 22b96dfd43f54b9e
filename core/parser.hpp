// The equation language: text -> syntax tree.
//
// Equations are Modelica-like ("J*der(w) = a.tau + b.tau",
// "y = if time < t0 then 0 else h"). The tree is purely syntactic: names and
// function calls are not resolved here (see core/lower.hpp for that).
//
//   equation := expr '=' expr
//   expr     := 'if' expr 'then' expr ('elseif' expr 'then' expr)* 'else' expr | or
//   or       := and ('or' and)* ;  and := not ('and' not)* ;  not := 'not' not | rel
//   rel      := arith (('<' | '<=' | '>' | '>=' | '==' | '<>' | '!=') arith)?
//   arith    := term (('+' | '-') term)* ;  term := unary (('*' | '/') unary)*
//   unary    := ('-' | '+') unary | power ;  power := primary ('^' unary)?
//   primary  := number | 'true' | 'false' | name | name '(' args ')' | '(' expr ')'
//   name     := segment ('.' segment)* ;  segment := identifier ('[' integer ']')?
//
// Syntax errors throw lever::InputError whose SourceLoc carries only the
// 1-based column of the offending token; the caller fills in file and line.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "core/expr.hpp"

namespace lever {

struct Ast {
  enum class Kind { Number, Boolean, Name, Unary, Binary, Call, If };
  Kind kind = Kind::Number;
  double number = 0.0;  // Number: its value; Boolean: 1 (true) or 0 (false)
  // Name: the dotted name without spaces ("capacitor[1].v"); Call: the function name;
  // Unary/Binary: the operator as written ("-", "not", "<>", "!=", ...).
  std::string text;
  Op op = Op::Const;  // Unary: Neg or Not; Binary: Add..Pow, Lt..Ne, And, Or
  // Unary: operand; Binary: lhs, rhs; Call: arguments;
  // If: cond, then, (cond, then for each elseif)..., else.
  std::vector<Ast> children;
  int column = 0;  // 1-based column of the node's token: literal, name, operator or 'if'
};

struct EquationAst {
  Ast lhs, rhs;
};

Ast parse_expression(std::string_view text);
EquationAst parse_equation(std::string_view text);  // exactly one top-level '='

// Fully parenthesized, so the structure of the tree is visible: "(a + (b * c))".
std::string to_string(const Ast& ast);

// Appends every name used as a value that `names` does not hold yet, in order of
// first appearance. Function names are not names; neither is the table name in
// table1(NAME, x). Built-in names such as `time` are included (see is_builtin_name).
void collect_names(const Ast& ast, std::vector<std::string>& names);

}  // namespace lever
