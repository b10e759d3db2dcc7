// A whole run: make_state, step until finished, close the open fixations.
#pragma once
#include <cstdint>
#include <functional>

#include "sim/scenario.hpp"
#include "sim/state.hpp"
#include "sim/step.hpp"

namespace ava {

using FrameCallback = std::function<void(const SimState&, const FrameLog&)>;

/// Runs the scenario with `seed`; `on_frame` sees every frame's log, then the
/// final log of the fixations closed at the end. Returns the final state.
SimState run_scenario(const Scenario& sc, std::uint64_t seed, FieldOfView* fov, const FrameCallback& on_frame);

}  // namespace ava
