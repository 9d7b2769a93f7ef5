// A PocketSphinx (0.8/5prealpha API) decoder with a grammar search and a free
// word-loop search over the same audio: the grammar gives the words, the
// difference of the two acoustic scores says whether the grammar fits the sound.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "sortcell/result.hpp"

struct ps_decoder_s;
struct cmd_ln_s;
struct fe_s;

namespace sortcell::speech {

struct DecoderOptions {
  std::filesystem::path model_dir;         // acoustic model (…/en-us/en-us)
  std::filesystem::path dictionary;        // cmudict-en-us.dict
  std::filesystem::path extra_dictionary;  // project pronunciations, may be empty
  double beam = 1e-48;                     // the library's defaults
  double word_beam = 7e-29;
  double language_weight = 6.5;
  int nbest = 10;
  // PocketSphinx's spectral noise removal keeps its noise estimate from one
  // utterance to the next: results would depend on what was decoded before.
  bool remove_noise = false;
  // More PocketSphinx arguments as name/value pairs ("-wip", "0.1", ...), applied
  // after the ones above; the decoder refuses unknown names or bad values.
  std::vector<std::string> extra_args;
  // Vocal tract length normalisation: the front end's frequency axis is scaled
  // by each factor in turn (PocketSphinx's inverse_linear warp); the grammar and
  // the word loop each score at their best one, and the grammar's decodes the
  // words. {1} = no search.
  std::vector<double> warps = {1.0};
  // Also hear British pronunciations of the grammar's and the word loop's words
  // (accent.hpp), added to the dictionary as alternates.
  bool british = true;
};

// Splits "-wip 0.1 -silprob 0.1" into name/value pairs; the message names what
// is wrong (an odd count, a name without its leading '-').
Result<std::vector<std::string>> split_decoder_args(const std::string& text);

// Reads VTLN warp factors ("0.9 1 1.1"); the message names a bad one.
Result<std::vector<double>> parse_warps(const std::string& text);

struct Hypothesis {
  std::string text;           // best grammar path, empty when none
  std::string accepted;       // the first of the n-best list that the caller accepts, or empty
  int frames = 0;             // 10 ms frames decoded
  double grammar_ascr = 0.0;  // acoustic score per frame of the grammar path (log)
  double loop_ascr = 0.0;     // the same for the free word loop
  double warp = 1.0;          // the VTLN factor the utterance was decoded with
  // How much worse the grammar's path fits than any sequence of words, per frame
  // (natural log). Both are word models, so a voice that fits the acoustic model
  // badly lowers both alike; speech outside the grammar raises the gap.
  double gap() const { return loop_ascr - grammar_ascr; }
};

class Decoder {
 public:
  static Result<std::unique_ptr<Decoder>> create(const DecoderOptions& options);
  ~Decoder();
  Decoder(const Decoder&) = delete;
  Decoder& operator=(const Decoder&) = delete;

  // True when the dictionary knows a pronunciation of `word`.
  bool knows(const std::string& word) const;
  // Replaces the grammar (JSGF text) and the word loop of its words. The message
  // names the problem when it is refused.
  Status set_grammar(const std::string& jsgf);
  // Decodes one utterance of 16 kHz samples with the grammar, then the word loop
  // (with several warps: both at each, then the grammar's words at its best).
  // `accept` picks the hypothesis: the best path when it accepts it, else the
  // first of the next n-best alternatives it accepts. The n-best search (A* over
  // the lattice) costs more than the decoding itself, so it runs only then.
  Result<Hypothesis> decode(const std::vector<std::int16_t>& samples,
                            const std::function<bool(const std::string&)>& accept);

 private:
  struct FrontEnd {  // PocketSphinx's feature extraction with one warp
    double warp = 1.0;
    fe_s* fe = nullptr;
    cmd_ln_s* config = nullptr;
  };
  struct Cepstra;
  Decoder() = default;
  void add_british_pronunciations(const std::set<std::string>& words);
  Result<double> run(const char* search, const Cepstra& cepstra, Hypothesis* words,
                     const std::function<bool(const std::string&)>& accept);

  ps_decoder_s* ps_ = nullptr;  // two searches: the grammar and the word loop
  cmd_ln_s* config_ = nullptr;
  std::vector<FrontEnd> front_ends_;  // one per warp
  DecoderOptions options_;
  bool has_grammar_ = false;
  std::set<std::string> british_done_;  // words whose British variants are in the dictionary
};

// Reads a CMU-style dictionary ("WORD  PH1 PH2 ...", '#' comments) into
// (word, phones) pairs; errors name the file and line.
struct Pronunciation {
  std::string word, phones;
};
Result<std::vector<Pronunciation>> read_dictionary(const std::filesystem::path& file);

}  // namespace sortcell::speech
