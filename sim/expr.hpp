// Condition expressions: text parsed once at load, evaluated every frame with
// no allocation. Grammar (scenarios/README.md):
//   expr    := or ; or := and ('or' and)* ; and := not ('and' not)*
//   not     := 'not' not | cmp
//   cmp     := sum (('<'|'<='|'>'|'>='|'=='|'!=') sum)?
//   sum     := term (('+'|'-') term)* ; term := unary (('*'|'/') unary)*
//   unary   := '-' unary | primary
//   primary := NUMBER | STRING | 'true' | 'false' | 'time' | 'frame'
//            | IDENT '(' args ')' | '(' expr ')'
// Functions: state(F), distance(P, P), inside(P, R), x(P), y(P), z(P), speed(F),
// where F names a figure or agent, P a figure, agent or site ("light.yellow"),
// R a region or a figure (its footprint).
#pragma once
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sim/math.hpp"

namespace ava {

/// A place an expression can name: a figure (agents are figures too) or a site.
struct PlaceRef {
  enum class Kind : std::uint8_t { Figure, Site };
  Kind kind = Kind::Figure;
  int index = -1;  ///< into Scenario::figures or Scenario::sites
};

/// What the loader knows, so that names are resolved at load, not per frame.
class ExprSymbols {
 public:
  virtual ~ExprSymbols() = default;
  virtual std::optional<PlaceRef> place(std::string_view name) const = 0;  ///< figure, agent or "figure.site"
  virtual std::optional<int> region(std::string_view name) const = 0;     ///< region, or figure footprint (negative: -1-figure)
  /// Index of state `value` of figure `figure`; nullopt if the figure has no such state.
  virtual std::optional<int> state_value(int figure, std::string_view value) const = 0;
  /// The state names of a figure, for error messages ("expected one of ...").
  virtual std::string state_names(int figure) const = 0;
};

/// What the world is now, read by evaluation. Implemented by the world (sim/world.hpp).
class ExprContext {
 public:
  virtual ~ExprContext() = default;
  virtual double time_s() const = 0;
  virtual std::int64_t frame() const = 0;
  virtual Vec3 position(PlaceRef p) const = 0;
  virtual double speed(int figure) const = 0;       ///< m/s
  virtual int state(int figure) const = 0;          ///< index into the figure's state names, -1 if none
  virtual bool inside(PlaceRef p, int region) const = 0;  ///< region as ExprSymbols::region encodes it
};

enum class ExprType : std::uint8_t { Bool, Number, State, String };

/// One parse or type error; `column` is 1-based within the expression text.
class ExprError : public std::runtime_error {
 public:
  ExprError(int column, const std::string& what) : std::runtime_error(what), column_(column) {}
  int column() const { return column_; }

 private:
  int column_;
};

class Expr {
 public:
  /// Parses and type-checks `text`; throws ExprError. `expected` is the type the
  /// caller needs (Bool for conditions).
  static Expr compile(std::string_view text, const ExprSymbols& symbols, ExprType expected = ExprType::Bool);

  bool eval_bool(const ExprContext& ctx) const;
  double eval_number(const ExprContext& ctx) const;
  ExprType type() const { return type_; }
  const std::string& text() const { return text_; }

  /// Figures and sites the expression reads (for dependency checks and docs).
  const std::vector<PlaceRef>& places() const { return places_; }

  enum class Op : std::uint8_t {
    Number, Bool, StateConst, Time, Frame,
    State, Distance, Inside, X, Y, Z, Speed,
    Neg, Add, Sub, Mul, Div,
    Lt, Le, Gt, Ge, Eq, Ne, And, Or, Not,
  };
  struct Node {
    Op op = Op::Number;
    ExprType type = ExprType::Number;
    int a = -1, b = -1;     ///< child node indices
    double number = 0.0;    ///< Number/Bool constant, or state index for StateConst
    PlaceRef place{};       ///< for place functions
    PlaceRef place2{};      ///< second place (distance)
    int region = 0;         ///< for Inside
  };

 private:
  double eval(int node, const ExprContext& ctx) const;
  std::string text_;
  std::vector<Node> nodes_;
  std::vector<PlaceRef> places_;
  int root_ = -1;
  ExprType type_ = ExprType::Bool;
  friend class ExprParser;
};

}  // namespace ava
