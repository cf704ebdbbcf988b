// The SVG plotter: well-formed XML, axis titles with units, one path per series, ticks.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "rig/report/figures.hpp"
#include "rig/report/svg_plot.hpp"

using namespace rig::report;

namespace {

// A small XML well-formedness check (the subset our writer emits): one root, every
// start tag closed in order, attributes quoted, only the five predefined entities.
// Returns an empty string if well-formed, else what is wrong.
std::string xml_problem(const std::string& s) {
  std::vector<std::string> stack;
  std::size_t i = 0;
  bool root_seen = false;
  while (i < s.size()) {
    if (s[i] == '&') {
      const auto semi = s.find(';', i);
      if (semi == std::string::npos) return "unterminated entity";
      const std::string ent = s.substr(i, semi - i + 1);
      if (ent != "&amp;" && ent != "&lt;" && ent != "&gt;" && ent != "&quot;" && ent != "&apos;")
        return "unknown entity " + ent;
      i = semi + 1;
      continue;
    }
    if (s[i] != '<') {
      if (stack.empty() && !std::isspace(static_cast<unsigned char>(s[i]))) return "text outside the root";
      ++i;
      continue;
    }
    if (s.compare(i, 5, "<?xml") == 0) {
      i = s.find("?>", i);
      if (i == std::string::npos) return "unterminated declaration";
      i += 2;
      continue;
    }
    const auto end = s.find('>', i);
    if (end == std::string::npos) return "unterminated tag";
    std::string tag = s.substr(i + 1, end - i - 1);
    i = end + 1;
    if (!tag.empty() && tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (stack.empty() || stack.back() != name) return "mismatched </" + name + ">";
      stack.pop_back();
      continue;
    }
    const bool self_closing = !tag.empty() && tag.back() == '/';
    if (self_closing) tag.pop_back();
    const auto sp = tag.find_first_of(" \n\t");
    const std::string name = tag.substr(0, sp);
    if (name.empty()) return "empty tag name";
    // Attributes: name="value" pairs, nothing else.
    std::string rest = sp == std::string::npos ? "" : tag.substr(sp);
    static const std::regex attr(R"(^\s*[A-Za-z_:][-A-Za-z0-9_:.]*="[^"<]*")");
    std::smatch m;
    while (std::regex_search(rest, m, attr)) rest = m.suffix();
    for (char c : rest)
      if (!std::isspace(static_cast<unsigned char>(c))) return "bad attribute syntax in <" + name + ">";
    if (stack.empty()) {
      if (root_seen) return "second root element";
      root_seen = true;
    }
    if (!self_closing) stack.push_back(name);
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  return root_seen ? "" : "no root element";
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

Figure sample_figure() {
  TexturePeaks a{"sandy loam", {{10, 0.196, 0.02}, {15, 1.275, 0.1}, {20, 1.765, 0.1}, {25, 1.471, 0.1}},
                 {{10, 0.19, 0.03}, {15, 1.3, 0.1}, {20, 1.7, 0.2}, {25, 1.5, 0.1}}};
  TexturePeaks b{"loam & <clay>", {{10, 0.098}, {25, 2.158}}, {{10, 0.1}, {25, 2.2}}};
  return peak_vs_water_figure("Adhesive force vs water content", "Adhesive force", {a, b});
}

}  // namespace

TEST(Svg, CheckerRejectsBrokenXml) {
  EXPECT_NE(xml_problem("<svg><g></svg>"), "");
  EXPECT_NE(xml_problem("<svg a=b></svg>"), "");
  EXPECT_NE(xml_problem("<svg>&nbsp;</svg>"), "");
  EXPECT_EQ(xml_problem("<?xml version=\"1.0\"?>\n<svg a=\"1\"><g/></svg>\n"), "");
}

TEST(Svg, OverlayIsWellFormedWithUnitsAndOnePathPerSeries) {
  rig::common::Curve measured, s1, s2;
  for (int i = 0; i <= 30; ++i) {
    measured.push_back({i * 0.1, double(i), 2.0 * i, rig::common::Phase::penetration});
    s1.push_back({i * 0.1, double(i), 1.9 * i, rig::common::Phase::penetration});
    s2.push_back({i * 0.1, double(i), 2.1 * i, rig::common::Phase::penetration});
  }
  for (int i = 30; i >= 0; --i) measured.push_back({6.0 - i * 0.1, double(i), -0.05 * i, rig::common::Phase::extraction});
  const auto svg = render_svg(force_displacement_overlay("Trial 7 vs twin", &measured, {s1, s2}));
  EXPECT_EQ(xml_problem(svg), "") << svg.substr(0, 400);
  EXPECT_NE(svg.find(">Displacement (mm)<"), std::string::npos);
  EXPECT_NE(svg.find(">Force (N)<"), std::string::npos);
  EXPECT_EQ(count(svg, "<path class=\"series\""), 3u);
  EXPECT_NE(svg.find("data-label=\"measured\""), std::string::npos);
  EXPECT_NE(svg.find("class=\"legend\""), std::string::npos);
  EXPECT_NE(svg.find("xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
}

TEST(Svg, PeakFigureEscapesTextAndHasPanelsAndErrorBars) {
  const auto svg = render_svg(sample_figure());
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_EQ(count(svg, "<g class=\"panel\">"), 2u);
  EXPECT_EQ(count(svg, "<path class=\"series\""), 4u);  // measured + simulated per panel
  EXPECT_EQ(count(svg, ">Water content (dry basis) (%)<"), 2u);
  EXPECT_EQ(count(svg, ">Adhesive force (N)<"), 2u);
  EXPECT_NE(svg.find("loam &amp; &lt;clay&gt;"), std::string::npos);
  EXPECT_EQ(count(svg, "class=\"errorbar\""), 2u);  // only the first panel has SDs
}

TEST(Svg, RejectsMismatchedSeries) {
  Plot p;
  Series bad;
  bad.label = "bad";
  bad.x = {1, 2};
  bad.y = {1};
  p.series.push_back(bad);
  EXPECT_THROW(render_svg(p), std::invalid_argument);
}

TEST(Svg, NiceTicksCoverTheRangeInRoundSteps) {
  const auto t = nice_ticks(0.098, 2.158);
  EXPECT_LE(t.lo, 0.098);
  EXPECT_GE(t.hi, 2.158);
  EXPECT_DOUBLE_EQ(t.step, 0.5);
  EXPECT_EQ(t.values.front(), 0.0);
  const auto u = nice_ticks(-3.2, 77.3);
  EXPECT_DOUBLE_EQ(u.step, 20.0);
  EXPECT_DOUBLE_EQ(u.lo, -20.0);
  EXPECT_DOUBLE_EQ(u.hi, 80.0);
}

TEST(Svg, WritesFigureForXmllint) {
  // Used by the ctest `report_svg_xmllint*` pair: an independent parser checks this file.
  const char* out = std::getenv("RIG_SVG_OUT");
  if (!out) GTEST_SKIP() << "RIG_SVG_OUT not set (run through ctest)";
  std::ofstream(out) << render_svg(sample_figure());
  SUCCEED();
}
