// The default config with `--set`-style overrides, for in-process tests. A test that
// passes an invalid override fails here, with the loader's message.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "curtain/config/load.hpp"

namespace curtain::testing {

inline config::Config config_with(const std::vector<std::string>& sets) {
  config::LoadResult r = config::load("", sets);
  EXPECT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors.front().str());
  return r.config;
}

}  // namespace curtain::testing
