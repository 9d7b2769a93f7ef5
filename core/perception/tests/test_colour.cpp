#include <doctest/doctest.h>

#include <algorithm>
#include <numeric>

#include "sortcell/perception/colour.hpp"

using namespace sortcell::perception;

namespace {
sortcell::Cloud patch(std::uint8_t r, std::uint8_t g, std::uint8_t b, int n = 50) {
  sortcell::Cloud c;
  for (int i = 0; i < n; ++i) {
    pcl::PointXYZRGBA p;
    // Shading: the same surface colour at brightness 50 % .. 100 %.
    const float k = 0.5f + 0.5f * i / (n - 1);
    p.r = static_cast<std::uint8_t>(r * k), p.g = static_cast<std::uint8_t>(g * k),
    p.b = static_cast<std::uint8_t>(b * k);
    c.push_back(p);
  }
  return c;
}
Indices all(const sortcell::Cloud& c) {
  Indices i(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) i[k] = static_cast<int>(k);
  return i;
}
}  // namespace

TEST_CASE("colour words of shaded patches") {
  struct Case {
    std::uint8_t r, g, b;
    const char* word;
  };
  for (const Case& c :
       {Case{200, 30, 30, "red"}, Case{90, 190, 40, "green"}, Case{240, 220, 40, "yellow"},
        Case{250, 140, 20, "orange"}, Case{110, 40, 140, "purple"}, Case{245, 245, 245, "white"}}) {
    const auto cloud = patch(c.r, c.g, c.b);
    const ColourEstimate e = measure_colour(cloud, all(cloud));
    CAPTURE(c.word);
    CHECK(e.word == c.word);
    CHECK(e.confidence > 0.5);
  }
}

TEST_CASE("single colour words") {
  CHECK(colour_word(to_hsv(10, 10, 10)) == "black");
  CHECK(colour_word(to_hsv(120, 120, 120)) == "grey");
  CHECK(colour_word(to_hsv(100, 60, 20)) == "brown");
  CHECK(colour_word(to_hsv(250, 170, 180)) == "pink");
  CHECK(colour_word(to_hsv(30, 60, 220)) == "blue");
}

TEST_CASE("HSV and CIELAB conversions") {
  const Hsv red = to_hsv(255, 0, 0);
  CHECK(red.h == doctest::Approx(0));
  CHECK(red.s == doctest::Approx(1));
  CHECK(to_hsv(0, 0, 255).h == doctest::Approx(240));
  const Lab white = to_lab(255, 255, 255);
  CHECK(white.l == doctest::Approx(100).epsilon(0.01));
  CHECK(std::abs(white.a) < 0.5);
  CHECK(to_lab(255, 0, 0).a > 60);
}

TEST_CASE("histograms: same colour close, different colours far, shading ignored") {
  const auto red = patch(200, 30, 30), red2 = patch(180, 40, 25), green = patch(90, 190, 40);
  const auto hr = colour_histogram(red, all(red)), hr2 = colour_histogram(red2, all(red2)),
             hg = colour_histogram(green, all(green));
  float sum = 0;
  for (float v : hr) sum += v;
  CHECK(sum == doctest::Approx(1.0));
  CHECK(histogram_distance(hr, hr2) < 0.1);
  CHECK(histogram_distance(hr, hg) > 0.8);
  CHECK(histogram_distance(hr, hr) == doctest::Approx(0.0).epsilon(1e-6));
  const sortcell::Cloud empty;
  const ColourEstimate none = measure_colour(empty, {});
  CHECK(none.word.empty());
}

TEST_CASE("colour correction: identity, tone curve and gains, undone by the inverse") {
  const ColourTable same = colour_table({});
  for (int v = 0; v < 256; ++v) CHECK(same[0][v] == v);

  // A yellow seen through a linear tone curve (power 2.2) is darker and more orange.
  sortcell::Cloud cloud = patch(230, 200, 40);
  const sortcell::Cloud original = cloud;
  correct_colours(colour_table({2.2, 1.0, 1.0}), all(cloud), cloud);
  const Hsv before = to_hsv(original[40].r, original[40].g, original[40].b),
            after = to_hsv(cloud[40].r, cloud[40].g, cloud[40].b);
  CHECK(after.h < before.h - 5.f);
  CHECK(after.s > before.s);
  CHECK(after.v < before.v);
  correct_colours(colour_table({1.0 / 2.2, 1.0, 1.0}), all(cloud), cloud);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    // Levels lost to rounding in the dark: within a few levels.
    CHECK(std::abs(cloud[i].r - original[i].r) <= 4);
    CHECK(std::abs(cloud[i].g - original[i].g) <= 4);
  }

  // Gains scale red and blue only, and clip at 255.
  sortcell::Cloud warm = patch(200, 100, 100, 2);
  correct_colours(colour_table({1.0, 1.5, 0.5}), all(warm), warm);
  CHECK(warm[1].r == 255);
  CHECK(warm[1].g == 100);
  CHECK(warm[1].b == 50);
  CHECK(ColourCorrection{}.identity());
  CHECK_FALSE(ColourCorrection{1.0, 1.1, 1.0}.identity());

  // The histogram built bin by bin is the cloud's.
  std::vector<float> built(histogram_bins(), 0.f);
  for (const auto& p : original) built[histogram_bin(to_hsv(p.r, p.g, p.b))] += 1.f / 50.f;
  const auto direct = colour_histogram(original, all(original));
  REQUIRE(built.size() == direct.size());
  for (std::size_t b = 0; b < built.size(); ++b) CHECK(built[b] == doctest::Approx(direct[b]));
}

TEST_CASE("hue votes spread by the colour noise: a clean and a noisy dark patch alike") {
  ColourHistogramOptions hard;
  hard.hue_bins = 36;
  ColourHistogramOptions soft = hard;
  soft.colour_noise = 4.f / 255.f;
  auto nonzero = [](const std::vector<float>& h) {
    return std::count_if(h.begin(), h.end(), [](float v) { return v > 1e-6f; });
  };
  // One dark plum-coloured point: one bin, or several around its hue summing to one.
  std::vector<float> one(histogram_bins(hard), 0.f), spread = one, bright = one;
  const Hsv plum = to_hsv(60, 20, 35), red = to_hsv(220, 30, 30);
  add_colour_vote(one, plum, 1.f, hard);
  add_colour_vote(spread, plum, 1.f, soft);
  add_colour_vote(bright, red, 1.f, soft);
  CHECK(nonzero(one) == 1);
  CHECK(nonzero(spread) >= 3);
  CHECK(std::accumulate(spread.begin(), spread.end(), 0.f) == doctest::Approx(1.0));
  CHECK(std::max_element(spread.begin(), spread.end()) - spread.begin() ==
        std::max_element(one.begin(), one.end()) - one.begin());
  CHECK(nonzero(bright) < nonzero(spread));  // chroma is what the hue's certainty rests on
  // A patch and the same patch with up to 8 levels of channel noise.
  sortcell::Cloud clean, noisy;
  std::uint32_t state = 1;
  auto jitter = [&](int v) {
    state = state * 1664525u + 1013904223u;
    return static_cast<std::uint8_t>(std::clamp(v + static_cast<int>(state >> 28) - 8, 0, 255));
  };
  for (int i = 0; i < 400; ++i) {
    pcl::PointXYZRGBA p;
    p.r = 60, p.g = 20, p.b = 35;
    clean.push_back(p);
    p.r = jitter(60), p.g = jitter(20), p.b = jitter(35);
    noisy.push_back(p);
  }
  const double hard_gap = histogram_distance(colour_histogram(clean, all(clean), hard),
                                             colour_histogram(noisy, all(noisy), hard), hard);
  const double soft_gap = histogram_distance(colour_histogram(clean, all(clean), soft),
                                             colour_histogram(noisy, all(noisy), soft), soft);
  CHECK(soft_gap < 0.75 * hard_gap);  // measured: 0.65
}
