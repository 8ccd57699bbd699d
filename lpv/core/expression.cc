#include "lpv/core/expression.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "lpv/core/error.h"

namespace lpv {

enum class Op { kNumber, kVariable, kAdd, kSub, kMul, kDiv, kNeg, kIntPow, kSqrt, kExp, kLog, kSin, kCos, kTable };

struct Expression::Node {
  Op op = Op::kNumber;
  double value = 0.0;     // kNumber
  std::size_t index = 0;  // kVariable
  int power = 0;          // kIntPow
  std::shared_ptr<const Node> a, b;
  // kTable: the table, one argument per axis, the partial's orders per axis.
  LookupTablePtr table;
  std::vector<std::shared_ptr<const Node>> args;
  std::vector<int> orders;
};

namespace {

using NodePtr = std::shared_ptr<const Expression::Node>;
constexpr int kMaxIntegerPower = 64;
constexpr double kPi = 3.14159265358979323846264338327950288;

NodePtr Make(Op op, NodePtr a = nullptr, NodePtr b = nullptr) {
  auto n = std::make_shared<Expression::Node>();
  n->op = op;
  n->a = std::move(a);
  n->b = std::move(b);
  return n;
}

NodePtr Number(double v) {
  auto n = std::make_shared<Expression::Node>();
  n->value = v;
  return n;
}

NodePtr Variable(std::size_t j) {
  auto n = std::make_shared<Expression::Node>();
  n->op = Op::kVariable;
  n->index = j;
  return n;
}

bool IsNumber(const NodePtr& n, double v) { return n->op == Op::kNumber && n->value == v; }

// Builders with the simplifications that keep derivatives small. Constants
// are folded only when the result is exact in floating point (0 and 1
// identities, negation), so that folding never changes the function.
NodePtr Add(NodePtr a, NodePtr b) {
  if (IsNumber(a, 0.0)) return b;
  if (IsNumber(b, 0.0)) return a;
  return Make(Op::kAdd, std::move(a), std::move(b));
}

NodePtr Neg(NodePtr a) {
  if (a->op == Op::kNumber) return Number(-a->value);
  if (a->op == Op::kNeg) return a->a;
  return Make(Op::kNeg, std::move(a));
}

NodePtr Sub(NodePtr a, NodePtr b) {
  if (IsNumber(b, 0.0)) return a;
  if (IsNumber(a, 0.0)) return Neg(std::move(b));
  return Make(Op::kSub, std::move(a), std::move(b));
}

NodePtr Mul(NodePtr a, NodePtr b) {
  if (IsNumber(a, 0.0) || IsNumber(b, 0.0)) return Number(0.0);
  if (IsNumber(a, 1.0)) return b;
  if (IsNumber(b, 1.0)) return a;
  if (IsNumber(a, -1.0)) return Neg(std::move(b));
  if (IsNumber(b, -1.0)) return Neg(std::move(a));
  return Make(Op::kMul, std::move(a), std::move(b));
}

NodePtr Div(NodePtr a, NodePtr b) {
  if (IsNumber(a, 0.0)) return Number(0.0);
  if (IsNumber(b, 1.0)) return a;
  return Make(Op::kDiv, std::move(a), std::move(b));
}

NodePtr IntPow(NodePtr a, int n) {
  if (n == 0) return Number(1.0);
  if (n == 1) return a;
  auto p = std::make_shared<Expression::Node>();
  p->op = Op::kIntPow;
  p->power = n;
  p->a = std::move(a);
  return p;
}

NodePtr Unary(Op op, NodePtr a) { return Make(op, std::move(a)); }

NodePtr TableCall(LookupTablePtr table, std::vector<NodePtr> args, std::vector<int> orders) {
  auto n = std::make_shared<Expression::Node>();
  n->op = Op::kTable;
  n->table = std::move(table);
  n->args = std::move(args);
  n->orders = std::move(orders);
  return n;
}

bool Depends(const NodePtr& n, std::size_t j) {
  if (!n) return false;
  if (n->op == Op::kVariable) return n->index == j;
  for (const NodePtr& arg : n->args) {
    if (Depends(arg, j)) return true;
  }
  return Depends(n->a, j) || Depends(n->b, j);
}

bool HasVariable(const NodePtr& n) {
  if (!n) return false;
  if (n->op == Op::kVariable) return true;
  for (const NodePtr& arg : n->args) {
    if (HasVariable(arg)) return true;
  }
  return HasVariable(n->a) || HasVariable(n->b);
}

NodePtr Differentiate(const NodePtr& n, std::size_t j) {
  if (!Depends(n, j)) return Number(0.0);
  const NodePtr& a = n->a;
  const NodePtr& b = n->b;
  switch (n->op) {
    case Op::kNumber:
      return Number(0.0);
    case Op::kVariable:
      return Number(1.0);
    case Op::kAdd:
      return Add(Differentiate(a, j), Differentiate(b, j));
    case Op::kSub:
      return Sub(Differentiate(a, j), Differentiate(b, j));
    case Op::kNeg:
      return Neg(Differentiate(a, j));
    case Op::kMul:
      return Add(Mul(Differentiate(a, j), b), Mul(a, Differentiate(b, j)));
    case Op::kDiv:
      // (a/b)' = a'/b - a b' / b^2
      return Sub(Div(Differentiate(a, j), b), Div(Mul(a, Differentiate(b, j)), IntPow(b, 2)));
    case Op::kIntPow:
      return Mul(Mul(Number(n->power), IntPow(a, n->power - 1)), Differentiate(a, j));
    case Op::kSqrt:
      return Div(Differentiate(a, j), Mul(Number(2.0), n));
    case Op::kExp:
      return Mul(n, Differentiate(a, j));
    case Op::kLog:
      return Div(Differentiate(a, j), a);
    case Op::kSin:
      return Mul(Unary(Op::kCos, a), Differentiate(a, j));
    case Op::kCos:
      return Neg(Mul(Unary(Op::kSin, a), Differentiate(a, j)));
    case Op::kTable: {
      // Chain rule over the arguments; a second derivative along one axis
      // of a multilinear interpolant is 0 inside its cells.
      NodePtr sum = Number(0.0);
      for (std::size_t k = 0; k < n->args.size(); ++k) {
        if (n->orders[k] >= 1 || !Depends(n->args[k], j)) continue;
        std::vector<int> orders = n->orders;
        ++orders[k];
        sum = Add(sum, Mul(TableCall(n->table, n->args, std::move(orders)), Differentiate(n->args[k], j)));
      }
      return sum;
    }
  }
  return Number(0.0);
}

NodePtr Replace(const NodePtr& n, std::size_t j, const NodePtr& value) {
  if (!n || !Depends(n, j)) return n;
  if (n->op == Op::kVariable) return value;
  auto copy = std::make_shared<Expression::Node>(*n);
  copy->a = Replace(n->a, j, value);
  copy->b = Replace(n->b, j, value);
  for (NodePtr& arg : copy->args) arg = Replace(arg, j, value);
  return copy;
}

double Eval(const NodePtr& n, const double* x) {
  switch (n->op) {
    case Op::kNumber:
      return n->value;
    case Op::kVariable:
      return x[n->index];
    case Op::kAdd:
      return Eval(n->a, x) + Eval(n->b, x);
    case Op::kSub:
      return Eval(n->a, x) - Eval(n->b, x);
    case Op::kNeg:
      return -Eval(n->a, x);
    case Op::kMul:
      return Eval(n->a, x) * Eval(n->b, x);
    case Op::kDiv:
      return Eval(n->a, x) / Eval(n->b, x);
    case Op::kIntPow:
      return std::pow(Eval(n->a, x), n->power);
    case Op::kSqrt:
      return std::sqrt(Eval(n->a, x));
    case Op::kExp:
      return std::exp(Eval(n->a, x));
    case Op::kLog:
      return std::log(Eval(n->a, x));
    case Op::kSin:
      return std::sin(Eval(n->a, x));
    case Op::kCos:
      return std::cos(Eval(n->a, x));
    case Op::kTable: {
      double at[LookupTable::kMaxDims];
      for (std::size_t k = 0; k < n->args.size(); ++k) at[k] = Eval(n->args[k], x);
      return n->table->Partial(at, n->orders.data());
    }
  }
  return 0.0;
}

Interval Encl(const NodePtr& n, const std::vector<Interval>& box) {
  switch (n->op) {
    case Op::kNumber:
      return Interval::Point(n->value);
    case Op::kVariable:
      return box[n->index];
    case Op::kAdd:
      return Encl(n->a, box) + Encl(n->b, box);
    case Op::kSub:
      return Encl(n->a, box) - Encl(n->b, box);
    case Op::kNeg:
      return -Encl(n->a, box);
    case Op::kMul:
      if (n->a == n->b) return IntegerPower(Encl(n->a, box), 2);
      return Encl(n->a, box) * Encl(n->b, box);
    case Op::kDiv:
      return Encl(n->a, box) / Encl(n->b, box);
    case Op::kIntPow:
      return IntegerPower(Encl(n->a, box), n->power);
    case Op::kSqrt:
      return Sqrt(Encl(n->a, box));
    case Op::kExp:
      return Exp(Encl(n->a, box));
    case Op::kLog:
      return Log(Encl(n->a, box));
    case Op::kSin:
      return Sin(Encl(n->a, box));
    case Op::kCos:
      return Cos(Encl(n->a, box));
    case Op::kTable: {
      Interval at[LookupTable::kMaxDims];
      for (std::size_t k = 0; k < n->args.size(); ++k) at[k] = Encl(n->args[k], box);
      return n->table->Enclose(at, n->orders.data());
    }
  }
  return Interval::Undefined();
}

std::size_t MaxIndex(const NodePtr& n) {
  if (!n) return 0;
  if (n->op == Op::kVariable) return n->index + 1;
  std::size_t m = std::max(MaxIndex(n->a), MaxIndex(n->b));
  for (const NodePtr& arg : n->args) m = std::max(m, MaxIndex(arg));
  return m;
}

std::string Render(const NodePtr& n, const std::vector<std::string>& v) {
  auto name = [](Op op) {
    switch (op) {
      case Op::kSqrt:
        return "sqrt";
      case Op::kExp:
        return "exp";
      case Op::kLog:
        return "log";
      case Op::kSin:
        return "sin";
      default:
        return "cos";
    }
  };
  switch (n->op) {
    case Op::kNumber: {
      const std::string s = FormatNumber(n->value);
      return n->value < 0.0 ? "(" + s + ")" : s;
    }
    case Op::kVariable:
      return n->index < v.size() ? v[n->index] : "x" + std::to_string(n->index);
    case Op::kAdd:
      return "(" + Render(n->a, v) + " + " + Render(n->b, v) + ")";
    case Op::kSub:
      return "(" + Render(n->a, v) + " - " + Render(n->b, v) + ")";
    case Op::kNeg:
      return "(-" + Render(n->a, v) + ")";
    case Op::kMul:
      return "(" + Render(n->a, v) + " * " + Render(n->b, v) + ")";
    case Op::kDiv:
      return "(" + Render(n->a, v) + " / " + Render(n->b, v) + ")";
    case Op::kIntPow:
      return "(" + Render(n->a, v) + "^" + (n->power < 0 ? "(" + std::to_string(n->power) + ")" : std::to_string(n->power)) + ")";
    case Op::kTable: {
      std::string out = n->table->name();
      if (std::any_of(n->orders.begin(), n->orders.end(), [](int o) { return o != 0; })) {
        out += "_d";
        for (int o : n->orders) out += std::to_string(o);
      }
      out += "(";
      for (std::size_t k = 0; k < n->args.size(); ++k) out += (k == 0 ? "" : ", ") + Render(n->args[k], v);
      return out + ")";
    }
    default:
      return std::string(name(n->op)) + "(" + Render(n->a, v) + ")";
  }
}

// Recursive-descent parser over the grammar in expression.h.
class Parser {
 public:
  Parser(const std::string& text, const std::vector<std::string>& variables,
         const std::vector<LookupTablePtr>& tables, const std::string& source, const std::string& field)
      : text_(text), variables_(variables), tables_(tables), source_(source), field_(field) {}

  NodePtr Run() {
    if (text_.find_first_not_of(" \t") == std::string::npos) Fail("empty expression");
    NodePtr e = ParseExpr();
    SkipSpace();
    if (pos_ < text_.size()) Fail("unexpected '" + std::string(1, text_[pos_]) + "'");
    return e;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    ThrowInputError(source_, field_, what + " at position " + std::to_string(pos_ + 1) + " of the expression", text_);
  }

  void SkipSpace() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }

  bool Accept(char c) {
    SkipSpace();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }

  NodePtr ParseExpr() {
    NodePtr e = ParseTerm();
    for (;;) {
      if (Accept('+')) {
        e = Add(e, ParseTerm());
      } else if (Accept('-')) {
        e = Sub(e, ParseTerm());
      } else {
        return e;
      }
    }
  }

  NodePtr ParseTerm() {
    NodePtr e = ParseUnary();
    for (;;) {
      if (Accept('*')) {
        e = Mul(e, ParseUnary());
      } else if (Accept('/')) {
        e = Div(e, ParseUnary());
      } else {
        return e;
      }
    }
  }

  NodePtr ParseUnary() {
    if (++depth_ > 200) Fail("expression nested too deeply");
    NodePtr e;
    if (Accept('-')) {
      e = Neg(ParseUnary());
    } else if (Accept('+')) {
      e = ParseUnary();
    } else {
      e = ParsePower();
    }
    --depth_;
    return e;
  }

  NodePtr ParsePower() {
    NodePtr base = ParsePrimary();
    if (!Accept('^')) return base;
    NodePtr exponent = ParseUnary();
    if (exponent->op == Op::kNumber) {
      const double p = exponent->value;
      if (p == std::round(p) && std::abs(p) <= kMaxIntegerPower) return IntPow(base, static_cast<int>(p));
      if (p == 0.5) return Unary(Op::kSqrt, base);
    }
    // a^b = exp(b log a), defined for a > 0.
    return Unary(Op::kExp, Mul(exponent, Unary(Op::kLog, base)));
  }

  NodePtr ParsePrimary() {
    SkipSpace();
    if (pos_ >= text_.size()) Fail("unexpected end");
    const char c = text_[pos_];
    if (Accept('(')) {
      NodePtr e = ParseExpr();
      if (!Accept(')')) Fail("expected ')'");
      return e;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return ParseNumber();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const std::size_t start = pos_;
      while (pos_ < text_.size() &&
             (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) {
        ++pos_;
      }
      const std::string name = text_.substr(start, pos_ - start);
      SkipSpace();
      if (pos_ < text_.size() && text_[pos_] == '(') {
        static const std::pair<const char*, Op> kFunctions[] = {
            {"sqrt", Op::kSqrt}, {"exp", Op::kExp}, {"log", Op::kLog}, {"sin", Op::kSin}, {"cos", Op::kCos}};
        for (const auto& [fname, op] : kFunctions) {
          if (name == fname) {
            Accept('(');
            NodePtr arg = ParseExpr();
            if (!Accept(')')) Fail("expected ')' after the argument of " + name);
            return Unary(op, arg);
          }
        }
        for (const LookupTablePtr& table : tables_) {
          if (table->name() == name) return ParseTableCall(table, start);
        }
        pos_ = start;
        std::string known = "sqrt, exp, log, sin, cos";
        for (const LookupTablePtr& table : tables_) known += ", " + table->name();
        Fail("unknown function '" + name + "' (known: " + known + ")");
      }
      for (std::size_t j = 0; j < variables_.size(); ++j) {
        if (variables_[j] == name) return Variable(j);
      }
      if (name == "pi") return Number(kPi);
      pos_ = start;
      std::string known;
      for (const std::string& v : variables_) known += (known.empty() ? "" : ", ") + v;
      Fail("unknown name '" + name + "' (known names: " + (known.empty() ? "none" : known) + ")");
    }
    Fail("unexpected '" + std::string(1, c) + "'");
  }

  NodePtr ParseTableCall(const LookupTablePtr& table, std::size_t start) {
    Accept('(');
    std::vector<NodePtr> args;
    args.push_back(ParseExpr());
    while (Accept(',')) args.push_back(ParseExpr());
    if (!Accept(')')) Fail("expected ')' or ',' in the arguments of table " + table->name());
    if (args.size() != table->dims()) {
      pos_ = start;
      Fail("table " + table->name() + " takes " + std::to_string(table->dims()) + " argument" +
           (table->dims() == 1 ? "" : "s") + ", not " + std::to_string(args.size()));
    }
    return TableCall(table, std::move(args), std::vector<int>(table->dims(), 0));
  }

  NodePtr ParseNumber() {
    const char* begin = text_.c_str() + pos_;
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end == begin) Fail("malformed number");
    if (!std::isfinite(v)) Fail("number out of range");
    pos_ += static_cast<std::size_t>(end - begin);
    return Number(v);
  }

  const std::string& text_;
  const std::vector<std::string>& variables_;
  const std::vector<LookupTablePtr>& tables_;
  const std::string& source_;
  const std::string& field_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace

Expression::Expression() : root_(Number(0.0)) {}

Expression Expression::Parse(const std::string& text, const std::vector<std::string>& variables,
                             const std::string& source, const std::string& field) {
  return Parse(text, variables, {}, source, field);
}

Expression Expression::Parse(const std::string& text, const std::vector<std::string>& variables,
                             const std::vector<LookupTablePtr>& tables, const std::string& source,
                             const std::string& field) {
  return Expression(Parser(text, variables, tables, source, field).Run());
}

Expression Expression::Constant(double value) { return Expression(Number(value)); }

double Expression::Evaluate(const double* x, std::size_t size) const {
  if (MaxIndex(root_) > size) throw std::invalid_argument("expression: too few variable values");
  return Eval(root_, x);
}

Expression Expression::Derivative(std::size_t j) const { return Expression(Differentiate(root_, j)); }

Expression Expression::Substitute(std::size_t j, const Expression& value) const {
  return Expression(Replace(root_, j, value.root_));
}

Interval Expression::Enclose(const std::vector<Interval>& box) const {
  if (MaxIndex(root_) > box.size()) throw std::invalid_argument("expression: too few variable intervals");
  return Encl(root_, box);
}

bool Expression::DependsOn(std::size_t j) const { return Depends(root_, j); }

bool Expression::IsConstant() const { return !HasVariable(root_); }

std::string Expression::ToString(const std::vector<std::string>& variables) const {
  return Render(root_, variables);
}

}  // namespace lpv
