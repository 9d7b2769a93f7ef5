// Measured colour of a set of points: a colour word for the semantic map and a
// hue/saturation histogram as a descriptor. Hue and saturation (HSV) carry the
// colour; brightness, which shading changes, only separates the achromatic bins.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sortcell/perception/preprocess.hpp"
#include "sortcell/types.hpp"

namespace sortcell::perception {

struct Hsv {
  float h = 0.f;  // degrees, 0..360
  float s = 0.f;  // 0..1
  float v = 0.f;  // 0..1
};
Hsv to_hsv(std::uint8_t r, std::uint8_t g, std::uint8_t b);

struct Lab {
  float l = 0.f;  // CIELAB (D65), L 0..100
  float a = 0.f;
  float b = 0.f;
};
Lab to_lab(std::uint8_t r, std::uint8_t g, std::uint8_t b);

// Thresholds of the colour words, in HSV.
struct ColourOptions {
  float black_value = 0.12f;      // v below: black
  float grey_saturation = 0.18f;  // s below: achromatic (white, grey or black)
  float white_value = 0.70f;      // achromatic with v above: white
  float brown_value = 0.45f;      // orange/yellow hue darker than this: brown
  float pink_saturation = 0.45f;  // red/purple hue paler than this and bright: pink
  float pink_value = 0.65f;
};

// The words measure_colour may return, in histogram order of colour_word_index().
const std::vector<std::string>& colour_words();
// red, orange, yellow, green, blue, purple, pink, brown, white, grey, black.
std::string colour_word(const Hsv& hsv, const ColourOptions& options = {});

// A colour estimate of a set of points: the word that most points vote for, the
// share of the points that voted for it and the share of votes per word (same order
// as colour_words()).
struct ColourEstimate {
  std::string word;          // empty when there were no points
  double confidence = 0.0;   // share of the votes of `word`, 0..1
  std::vector<float> votes;  // per word of colour_words(), sums to 1
};
ColourEstimate measure_colour(const Cloud& cloud, const Indices& indices,
                              const ColourOptions& options = {});

// A normalised histogram: hue_bins x sat_bins chromatic bins followed by
// grey_bins achromatic bins (dark to bright). Sums to 1 (all zero without points).
struct ColourHistogramOptions {
  int hue_bins = 12;
  int sat_bins = 2;
  int grey_bins = 3;
  float grey_saturation = 0.18f;  // s below: achromatic
  float black_value = 0.12f;      // v below: achromatic whatever s is
  // A colour channel's noise (0..1). A chromatic vote is spread over the hues that noise
  // gives its colour, wide where the chroma is low (a dark plum), so sensors with more
  // or less colour noise than the models were built with give alike histograms. 0: one
  // bin a vote.
  float colour_noise = 0.f;
};
// Adds one colour's vote of `weight` to a histogram of `options`' layout.
void add_colour_vote(std::vector<float>& histogram, const Hsv& colour, float weight,
                     const ColourHistogramOptions& options = {});
std::vector<float> colour_histogram(const Cloud& cloud, const Indices& indices,
                                    const ColourHistogramOptions& options = {});
// The histogram's length, and the bin of one colour (to build a histogram of colours
// that are not a cloud's).
std::size_t histogram_bins(const ColourHistogramOptions& options = {});
std::size_t histogram_bin(const Hsv& colour, const ColourHistogramOptions& options = {});

// A colour correction: a power on each channel's value (0..1, the tone curve), then
// gains of red and blue against green. Another camera or renderer differs in both: a
// lamp or a white balance casts every colour, and an image written linear instead of
// sRGB-encoded has another tone curve. Brightness alone changes neither hue nor
// saturation, so green keeps its gain of 1.
struct ColourCorrection {
  double gamma = 1.0, red = 1.0, blue = 1.0;
  bool identity() const { return gamma == 1.0 && red == 1.0 && blue == 1.0; }
};
// The corrected level of each of the 256 levels, per channel (red, green, blue).
using ColourTable = std::array<std::array<std::uint8_t, 256>, 3>;
ColourTable colour_table(const ColourCorrection& correction);
void correct_colours(const ColourTable& table, const Indices& indices, Cloud& cloud);

// Distance between two normalised histograms: 1 - Bhattacharyya coefficient, 0..1.
// Hue bins are smoothed with their neighbours first, so a small hue shift costs little.
double histogram_distance(const std::vector<float>& a, const std::vector<float>& b,
                          const ColourHistogramOptions& options = {});

}  // namespace sortcell::perception
