#include "viz/picture_inputs.hpp"

namespace ava::viz {

Rgb level_color(Level l) {
  switch (l) {
    case Level::Intentional: return kIntentionalColor;
    case Level::Exogenous: return kExogenousColor;
    case Level::Spontaneous: return kSpontaneousColor;
  }
  return kIntentionalColor;
}

}  // namespace ava::viz
