// British (Received Pronunciation) variants of General American pronunciations,
// so that the US acoustic model and dictionary also hear British speakers.
#pragma once

#include <string>

namespace sortcell::speech {

// The CMU phones `phones` of `word` ("B AE S K AH T" of "basket") as a British
// speaker says them ("B AA S K AH T"), by rule: no R after a vowel unless a vowel
// follows (R after IH, EH, UH leaves AH: near, pair, sure); an unstressed ER
// (not the word's first vowel) before a consonant is AH; AA in words spelt with
// o and no a is AO (box, stop); AE before S and a consonant, F, TH, or N and T,
// S or CH is AA (basket, after, plant). Returns `phones` when nothing applies.
std::string british_pronunciation(const std::string& word, const std::string& phones);

}  // namespace sortcell::speech
