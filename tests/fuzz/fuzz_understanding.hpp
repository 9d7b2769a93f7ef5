// Command understanding (lexical, syntax and semantic analysis), English and
// Chinese, as `sortcell parse` runs it: the analysis and its JSON.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "fuzz_support.hpp"
#include "sortcell/understanding/understanding.hpp"

namespace sortcell::fuzz {

inline const understanding::Understanding& fuzz_understanding() {
  static const understanding::Understanding u = [] {
    auto loaded = understanding::Understanding::load(SORTCELL_FUZZ_SOURCE_DIR "/configs/lexicon");
    require(loaded.ok(), "the lexicons load", loaded.ok() ? "" : loaded.message());
    return std::move(*loaded);
  }();
  return u;
}

// `lang`: en, zh or auto. The first byte picks the viewpoint, so both are reached.
inline int fuzz_one_understanding(const std::uint8_t* data, std::size_t size,
                                  const std::string& lang) {
  const auto viewpoint = size > 0 && (data[0] & 1) ? understanding::Viewpoint::Operator
                                                   : understanding::Viewpoint::Robot;
  const std::string_view text = as_text(data, size);
  const auto& u = fuzz_understanding();
  const auto analysis = u.analyse(text, lang, viewpoint);
  const std::string json = understanding::analysis_to_json(analysis, true);
  const auto parsed = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
  require(parsed.is_object(), "`sortcell parse` prints one valid JSON object", json);
  const Command command = u.understand(text, lang, viewpoint);
  require(command.intent == analysis.command.intent, "understand() agrees with analyse()");
  return 0;
}

inline int fuzz_one_understanding_en(const std::uint8_t* data, std::size_t size) {
  return fuzz_one_understanding(data, size, "en");
}
inline int fuzz_one_understanding_zh(const std::uint8_t* data, std::size_t size) {
  return fuzz_one_understanding(data, size, "zh");
}

}  // namespace sortcell::fuzz
