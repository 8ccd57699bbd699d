// Scalar expressions in named variables, for user-supplied basis functions
// (LPVTools-style parameter-dependent Lyapunov matrices P(rho) = P_0 +
// sum_k f_k(rho) P_k with f_k such as 1/rho or sqrt(rho)).
//
// Grammar (usual precedence; ^ binds tighter than unary minus and is right
// associative, so -x^2 = -(x^2)):
//   expr    := term (('+' | '-') term)*
//   term    := unary (('*' | '/') unary)*
//   unary   := ('+' | '-') unary | power
//   power   := primary ('^' unary)?
//   primary := number | name | name '(' expr (',' expr)* ')' | '(' expr ')'
// Names are the variables given to Parse and the constant `pi`; functions
// are sqrt, exp, log (natural), sin, cos, and the lookup tables given to
// Parse (lpv/core/lookup_table.h), called with one argument per table axis:
// CX(alpha, el). A table's partial derivatives are exact inside its cells
// (at a breakpoint the cell above's, see lookup_table.h). A power with a constant integer
// exponent (|n| <= 64) is kept exact; any other power a^b is exp(b log a),
// defined only for a > 0.
//
// An expression can be evaluated at a point, differentiated symbolically
// (Derivative gives another Expression), and enclosed over a box by interval
// arithmetic with outward rounding (lpv/core/interval.h): Enclose(box)
// contains f(x) for every x in the box, or is undefined when f may be
// undefined somewhere in it (a division by an interval containing 0, log or
// sqrt of a non-positive interval). Expressions are immutable values, cheap
// to copy (shared trees), and safe to use from several threads. ToString
// renders a partial derivative of a table, which has no syntax of its own,
// as NAME_d<orders>(...), e.g. CX_d10(alpha, el) for dCX/dalpha; such a
// rendering does not parse back.
#ifndef LPV_CORE_EXPRESSION_H_
#define LPV_CORE_EXPRESSION_H_

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "lpv/core/interval.h"
#include "lpv/core/lookup_table.h"

namespace lpv {

class Expression {
 public:
  struct Node;

  /// The constant 0.
  Expression();

  /// Parses `text` over `variables` (variable j is variables[j]). Throws
  /// InputError (source `source`, field `field`) for a syntax error (with
  /// its position), an unknown name or function, or a non-finite number.
  static Expression Parse(const std::string& text, const std::vector<std::string>& variables,
                          const std::string& source, const std::string& field);
  /// The same with lookup tables callable by name (names distinct from the
  /// variables and the built-in functions: the caller checks). Also throws
  /// InputError for a call with the wrong number of arguments.
  static Expression Parse(const std::string& text, const std::vector<std::string>& variables,
                          const std::vector<LookupTablePtr>& tables, const std::string& source,
                          const std::string& field);
  static Expression Constant(double value);

  /// f(x); x has at least as many entries as the highest variable index used
  /// (std::invalid_argument otherwise). NaN or inf where f is undefined.
  double Evaluate(const double* x, std::size_t size) const;
  double Evaluate(const std::vector<double>& x) const { return Evaluate(x.data(), x.size()); }
  /// df/dx_j, simplified (constant folding of 0 and 1).
  Expression Derivative(std::size_t j) const;
  /// f with variable j replaced by `value` (an expression over the same
  /// variables; its own occurrences of j are kept), e.g. a named
  /// intermediate quantity inlined into the expressions that use it.
  Expression Substitute(std::size_t j, const Expression& value) const;
  /// An interval containing f over the box (one interval per variable; the
  /// same size rule as Evaluate); undefined when f may be undefined there.
  Interval Enclose(const std::vector<Interval>& box) const;
  /// Whether variable j occurs.
  bool DependsOn(std::size_t j) const;
  /// Whether the expression is a constant (no variable occurs).
  bool IsConstant() const;
  /// A fully parenthesised rendering (parses back to the same function).
  std::string ToString(const std::vector<std::string>& variables) const;

 private:
  explicit Expression(std::shared_ptr<const Node> root) : root_(std::move(root)) {}
  std::shared_ptr<const Node> root_;
};

}  // namespace lpv

#endif  // LPV_CORE_EXPRESSION_H_
