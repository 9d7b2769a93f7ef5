// The JSGF grammar of the commands the cell understands, generated from the
// understanding's lexicon and weighted toward what is in the cell right now.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "sortcell/speech_io.hpp"
#include "sortcell/understanding/lexicon.hpp"

namespace sortcell::speech {

struct GrammarOptions {
  // Weight of a scene's own words (objects, colours, containers, locations)
  // against 1 for every other word of their class: close calls go to the scene.
  double scene_weight = 3.0;
  // The lexicon's dropped words that may open or close a command (politeness);
  // only those the lexicon lists are used.
  std::vector<std::string> polite = {"please", "kindly", "could you", "can you", "would you",
                                     "will you", "could you please", "can you please",
                                     "would you please", "robot", "hey", "now", "thank you",
                                     "thanks", "okay", "ok"};
};

struct Grammar {
  std::string jsgf;
  std::vector<std::string> skipped;  // lexicon phrases left out: a word without pronunciation
};

// `knows` says whether the decoder has a pronunciation for a single word.
Grammar build_grammar(const understanding::Lexicon& lexicon, const Vocabulary& scene,
                      const std::function<bool(const std::string&)>& knows,
                      const GrammarOptions& options = {});

}  // namespace sortcell::speech
