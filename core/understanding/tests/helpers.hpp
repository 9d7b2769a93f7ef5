// Shared by the understanding tests: the real lexicons of configs/lexicon.
#pragma once

#include <doctest/doctest.h>

#include "sortcell/understanding/understanding.hpp"

namespace sortcell::understanding::test {

inline const Understanding& nlu() {
  static const Understanding u = [] {
    auto loaded = Understanding::load(SORTCELL_TEST_LEXICON_DIR);
    REQUIRE_MESSAGE(loaded.ok(), (loaded.ok() ? "" : loaded.message()));
    return std::move(*loaded);
  }();
  return u;
}

}  // namespace sortcell::understanding::test
