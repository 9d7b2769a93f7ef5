#include "accent.hpp"

#include <algorithm>
#include <set>
#include <sstream>
#include <vector>

namespace sortcell::speech {
namespace {
bool is_vowel(const std::string& phone) {
  static const std::set<std::string> vowels = {"AA", "AE", "AH", "AO", "AW", "AY", "EH", "ER",
                                               "EY", "IH", "IY", "OW", "OY", "UH", "UW"};
  return vowels.count(phone) > 0;
}
}  // namespace

std::string british_pronunciation(const std::string& word, const std::string& phones) {
  std::vector<std::string> in;
  std::istringstream split(phones);
  for (std::string p; split >> p;) in.push_back(p);
  const auto at = [&](std::size_t i) { return i < in.size() ? in[i] : std::string(); };
  const bool lot = word.find('o') != std::string::npos && word.find('a') == std::string::npos;

  std::vector<std::string> out;
  bool seen_vowel = false;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const std::string& p = in[i];
    const std::string next = at(i + 1), after = at(i + 2);
    const bool vowel_follows = is_vowel(next);
    if (p == "R" && i > 0 && is_vowel(in[i - 1]) && !vowel_follows) {
      if (in[i - 1] == "IH" || in[i - 1] == "EH" || in[i - 1] == "UH") out.push_back("AH");
      continue;
    }
    if (p == "ER" && seen_vowel && !vowel_follows) {
      out.push_back("AH");
      continue;
    }
    seen_vowel = seen_vowel || is_vowel(p);
    if (p == "AA" && lot) {
      out.push_back("AO");
    } else if (p == "AE" &&
               ((next == "S" && !after.empty() && !is_vowel(after)) || next == "F" ||
                next == "TH" || (next == "N" && (after == "T" || after == "S" || after == "CH")))) {
      out.push_back("AA");
    } else {
      out.push_back(p);
    }
  }
  std::string joined;
  for (const auto& p : out) joined += (joined.empty() ? "" : " ") + p;
  return joined;
}

}  // namespace sortcell::speech
