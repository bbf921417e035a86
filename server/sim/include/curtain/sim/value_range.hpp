// The valid range of a numeric setting, declared next to its field in a Def struct
// (`static constexpr ValueRange iterations_range{1, 1000};`). That is the one place the
// range is written: the config schema (config/src/schema.cpp) validates, prints and documents
// it from there. Header-only and dependency-free, so every module's defs.hpp can use it.
#pragma once

namespace curtain::sim {

struct ValueRange {
  // In the unit of the setting's config key (which for a duration may differ from the
  // field's: sim.timestep_ms is ms, StepDef::timestep_ns is ns). Infinite bounds are
  // allowed (std::numeric_limits<double>::infinity()).
  double min = 0.0;
  double max = 0.0;
  // (min, max] instead of [min, max].
  bool min_exclusive = false;

  // Whether `v` lies in the range; NaN never does.
  constexpr bool contains(double v) const { return (min_exclusive ? v > min : v >= min) && v <= max; }
};

}  // namespace curtain::sim
