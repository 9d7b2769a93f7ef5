#include "sortcell/perception/colour.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace sortcell::perception {
namespace {

enum Word { kRed, kOrange, kYellow, kGreen, kBlue, kPurple, kPink, kBrown, kWhite, kGrey, kBlack };

int word_index(const Hsv& c, const ColourOptions& o) {
  if (c.v < o.black_value) return kBlack;
  if (c.s < o.grey_saturation) return c.v > o.white_value ? kWhite : kGrey;
  const float h = c.h;
  int hue;
  if (h < 15.f || h >= 340.f)
    hue = kRed;
  else if (h < 40.f)
    hue = kOrange;
  else if (h < 70.f)
    hue = kYellow;
  else if (h < 170.f)
    hue = kGreen;
  else if (h < 260.f)
    hue = kBlue;
  else
    hue = kPurple;
  if ((hue == kOrange || hue == kYellow) && c.v < o.brown_value) return kBrown;
  if ((hue == kRed || hue == kPurple) && c.s < o.pink_saturation && c.v > o.pink_value)
    return kPink;
  return hue;
}

float srgb_to_linear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

float lab_f(float t) {
  constexpr float d = 6.f / 29.f;
  return t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.f / 29.f;
}

}  // namespace

Hsv to_hsv(std::uint8_t r8, std::uint8_t g8, std::uint8_t b8) {
  const float r = r8 / 255.f, g = g8 / 255.f, b = b8 / 255.f;
  const float mx = std::max({r, g, b}), mn = std::min({r, g, b});
  const float delta = mx - mn;
  Hsv out;
  out.v = mx;
  out.s = mx > 0.f ? delta / mx : 0.f;
  if (delta <= 0.f) return out;
  float h;
  if (mx == r)
    h = 60.f * std::fmod((g - b) / delta, 6.f);
  else if (mx == g)
    h = 60.f * ((b - r) / delta + 2.f);
  else
    h = 60.f * ((r - g) / delta + 4.f);
  if (h < 0.f) h += 360.f;
  out.h = h;
  return out;
}

Lab to_lab(std::uint8_t r8, std::uint8_t g8, std::uint8_t b8) {
  const float r = srgb_to_linear(r8 / 255.f), g = srgb_to_linear(g8 / 255.f),
              b = srgb_to_linear(b8 / 255.f);
  // sRGB (D65) -> XYZ, normalised by the white point.
  const float x = (0.4124f * r + 0.3576f * g + 0.1805f * b) / 0.95047f;
  const float y = 0.2126f * r + 0.7152f * g + 0.0722f * b;
  const float z = (0.0193f * r + 0.1192f * g + 0.9505f * b) / 1.08883f;
  const float fx = lab_f(x), fy = lab_f(y), fz = lab_f(z);
  return {116.f * fy - 16.f, 500.f * (fx - fy), 200.f * (fy - fz)};
}

const std::vector<std::string>& colour_words() {
  static const std::vector<std::string> words{"red",  "orange", "yellow", "green", "blue", "purple",
                                              "pink", "brown",  "white",  "grey",  "black"};
  return words;
}

std::string colour_word(const Hsv& hsv, const ColourOptions& options) {
  return colour_words()[word_index(hsv, options)];
}

ColourEstimate measure_colour(const Cloud& cloud, const Indices& indices,
                              const ColourOptions& options) {
  ColourEstimate out;
  const std::size_t words = colour_words().size();
  out.votes.assign(words, 0.f);
  if (indices.empty()) return out;
  for (int i : indices) {
    const auto& p = cloud[i];
    out.votes[word_index(to_hsv(p.r, p.g, p.b), options)] += 1.f;
  }
  const float n = static_cast<float>(indices.size());
  for (auto& v : out.votes) v /= n;
  // Chromatic words win over achromatic ones when they hold a fair share: the dark
  // shaded rim and specular highlights of a red apple must not make it black or white.
  std::size_t best = 0;
  float best_votes = -1.f;
  for (std::size_t w = 0; w < words; ++w) {
    const bool achromatic = w == kWhite || w == kGrey || w == kBlack;
    const float weight = achromatic ? 0.5f : 1.f;
    if (out.votes[w] * weight > best_votes) {
      best_votes = out.votes[w] * weight;
      best = w;
    }
  }
  out.word = colour_words()[best];
  out.confidence = out.votes[best];
  return out;
}

std::size_t histogram_bins(const ColourHistogramOptions& o) {
  const int bins = o.hue_bins * o.sat_bins + o.grey_bins;
  return static_cast<std::size_t>(bins);
}

std::size_t histogram_bin(const Hsv& c, const ColourHistogramOptions& o) {
  const int chromatic = o.hue_bins * o.sat_bins;
  if (c.s < o.grey_saturation || c.v < o.black_value) {
    const int grey = chromatic + std::min(o.grey_bins - 1, static_cast<int>(c.v * o.grey_bins));
    return static_cast<std::size_t>(grey);
  }
  const int hb = std::min(o.hue_bins - 1, static_cast<int>(c.h / 360.f * o.hue_bins));
  const float s = (c.s - o.grey_saturation) / (1.f - o.grey_saturation);
  const int sb = std::min(o.sat_bins - 1, static_cast<int>(s * o.sat_bins));
  const int bin = sb * o.hue_bins + hb;
  return static_cast<std::size_t>(bin);
}

void add_colour_vote(std::vector<float>& hist, const Hsv& c, float weight,
                     const ColourHistogramOptions& o) {
  const std::size_t bin = histogram_bin(c, o);
  const float chroma = c.s * c.v;  // max - min of the channels
  const auto chromatic = static_cast<std::size_t>(o.hue_bins * o.sat_bins);
  // A channel's noise n moves the hue by about 60 deg * sqrt(2) * n / chroma; the vote
  // is spread evenly over the hues within sqrt(3) of that (a box of the same spread), at
  // most 60 deg either side. One narrower than a quarter bin stays in its bin.
  const float half =
      o.colour_noise > 0.f && bin < chromatic
          ? std::min(60.f, 1.7320508f * 84.852814f * o.colour_noise / std::max(chroma, 1e-3f))
          : 0.f;
  const float width = 360.f / static_cast<float>(o.hue_bins);
  if (half < 0.25f * width) {
    hist[bin] += weight;
    return;
  }
  float* row = hist.data() + (bin - bin % static_cast<std::size_t>(o.hue_bins));
  const float lo = c.h - half, hi = c.h + half, share = weight / (hi - lo);
  const int first = static_cast<int>(std::floor(lo / width));
  const int last = static_cast<int>(std::ceil(hi / width));
  for (int k = first; k < last; ++k) {
    const float edge = static_cast<float>(k) * width;
    const float overlap = std::min(hi, edge + width) - std::max(lo, edge);
    const int wrapped = k < 0 ? k + o.hue_bins : k >= o.hue_bins ? k - o.hue_bins : k;
    row[wrapped] += share * overlap;
  }
}

std::vector<float> colour_histogram(const Cloud& cloud, const Indices& indices,
                                    const ColourHistogramOptions& o) {
  std::vector<float> hist(histogram_bins(o), 0.f);
  if (indices.empty()) return hist;
  const float weight = 1.f / static_cast<float>(indices.size());
  for (int i : indices) {
    const auto& p = cloud[i];
    add_colour_vote(hist, to_hsv(p.r, p.g, p.b), weight, o);
  }
  return hist;
}

ColourTable colour_table(const ColourCorrection& c) {
  ColourTable t{};
  const double gain[3] = {c.red, 1.0, c.blue};
  for (std::size_t v = 0; v < 256; ++v) {
    const double toned = 255.0 * std::pow(static_cast<double>(v) / 255.0, c.gamma);
    for (std::size_t ch = 0; ch < 3; ++ch)
      t[ch][v] = static_cast<std::uint8_t>(std::clamp(std::lround(gain[ch] * toned), 0L, 255L));
  }
  return t;
}

void correct_colours(const ColourTable& t, const Indices& indices, Cloud& cloud) {
  for (int i : indices) {
    auto& p = cloud[static_cast<std::size_t>(i)];
    p.r = t[0][p.r], p.g = t[1][p.g], p.b = t[2][p.b];
  }
}

double histogram_distance(const std::vector<float>& a, const std::vector<float>& b,
                          const ColourHistogramOptions& o) {
  if (a.size() != b.size() || a.empty()) return 1.0;
  // Circular smoothing of the hue bins (1/4, 1/2, 1/4) so neighbouring hues overlap.
  auto smooth = [&](const std::vector<float>& h) {
    std::vector<float> out = h;
    for (int s = 0; s < o.sat_bins; ++s)
      for (int k = 0; k < o.hue_bins; ++k) {
        const int prev = (k + o.hue_bins - 1) % o.hue_bins, next = (k + 1) % o.hue_bins;
        out[s * o.hue_bins + k] = 0.5f * h[s * o.hue_bins + k] +
                                  0.25f * (h[s * o.hue_bins + prev] + h[s * o.hue_bins + next]);
      }
    return out;
  };
  const bool layout_ok =
      static_cast<std::size_t>(o.hue_bins * o.sat_bins + o.grey_bins) == a.size();
  const std::vector<float> sa = layout_ok ? smooth(a) : a, sb = layout_ok ? smooth(b) : b;
  double bc = 0.0, na = 0.0, nb = 0.0;
  for (std::size_t i = 0; i < sa.size(); ++i) {
    bc += std::sqrt(static_cast<double>(sa[i]) * sb[i]);
    na += sa[i];
    nb += sb[i];
  }
  if (na <= 0 || nb <= 0) return 1.0;
  return std::clamp(1.0 - bc / std::sqrt(na * nb), 0.0, 1.0);
}

}  // namespace sortcell::perception
