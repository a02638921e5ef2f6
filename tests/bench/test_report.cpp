// Report tables against direct counts of the database, and the progress lines.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "fingerbench/bench/fake_trial.hpp"
#include "fingerbench/bench/progress.hpp"
#include "fingerbench/bench/report.hpp"
#include "fingerbench/bench/report_document.hpp"
#include "fingerbench/bench/sqlite.hpp"
#include "fingerbench/bench/sweep_runner.hpp"

namespace fb = fingerbench::bench;
namespace fs = std::filesystem;

namespace {

class Report : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: ctest runs each test of this suite in its own process, in parallel.
    dir_ = fs::path(FINGERBENCH_BINARY_DIR) / "test-bench-tmp" /
           ("Report-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "s.yaml") << "name: report-test\nscenario: default\nseeds: 6\naxes:\n"
                                      "  - grid:\n      policy: [paper, open-loop]\n"
                                      "      object.friction: [0.3, 0.9]\n"
                                      "  - zip: {object: [tin, mug], object.mass: [0.2, 0.4]}\n";
    fb::SweepJob job;
    job.sweep_file = dir_ / "s.yaml";
    job.out = dir_ / "r.sqlite";
    fb::execute_sweep(job, [](const auto& r) { return fb::fake_trial(r); }, {});
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static std::int64_t count(const std::string& where) {
    fb::Database db(dir_ / "r.sqlite", fb::Database::Mode::ReadOnly);
    fb::Statement q(db, "SELECT count(*) FROM trials t WHERE " + where);
    q.step();
    return q.int64(0);
  }

  static inline fs::path dir_;
};

}  // namespace

TEST_F(Report, TablesMatchDirectCounts) {
  const auto d = fb::compute_report(dir_ / "r.sqlite");
  EXPECT_EQ(d.stored_trials, 48);
  ASSERT_EQ(d.by_policy.size(), 2u);
  EXPECT_EQ(d.by_policy[0].policy, "paper");  // first appearance in plan order
  ASSERT_EQ(d.by_policy_object_friction.size(), 2u * 2u * 2u);
  for (const auto& g : d.by_policy_object_friction) {
    const std::string where = "policy = '" + g.policy + "' AND object = '" + g.object +
                              "' AND (SELECT value FROM trial_params p WHERE p.trial_index = "
                              "t.trial_index AND p.key = 'object.friction') = '" +
                              g.friction + "'";
    EXPECT_EQ(g.trials, count(where));
    EXPECT_EQ(g.success.successes, count(where + " AND outcome = 'completed'"));
    EXPECT_EQ(g.drop.successes, count(where + " AND outcome = 'dropped'"));
    EXPECT_EQ(g.stop.successes, count(where + " AND outcome LIKE '%_stop'"));
    EXPECT_LE(g.success.low, g.success.estimate);
    EXPECT_GE(g.success.high, g.success.estimate);
  }
  // Frictions sort numerically within a policy and object.
  EXPECT_EQ(d.by_policy_object_friction[0].friction, "0.3");
  EXPECT_EQ(d.by_policy_object_friction[1].friction, "0.9");
}

TEST_F(Report, WritesMarkdownAndHtmlWithTheTables) {
  fb::ReportOptions options;
  options.plots = false;
  fb::write_report(dir_ / "r.sqlite", dir_ / "out", options);
  std::stringstream md, html;
  md << std::ifstream(dir_ / "out" / "report.md").rdbuf();
  html << std::ifstream(dir_ / "out" / "report.html").rdbuf();
  EXPECT_NE(md.str().find("| paper | tin | 0.3 | 6 |"), std::string::npos) << md.str();
  EXPECT_NE(md.str().find("| errors |"), std::string::npos);
  EXPECT_NE(md.str().find("48 of 48 trials"), std::string::npos);
  EXPECT_NE(html.str().find("<td class=\"text\">open-loop</td>"), std::string::npos);
  EXPECT_EQ(html.str().find("<img"), std::string::npos);  // no plots asked for
}

TEST_F(Report, HtmlShowsMarkdownMarksAsMarkupAndWrapsEveryTableInAScrollBox) {
  const auto html = fb::report_html(fb::compute_report(dir_ / "r.sqlite"), {});
  EXPECT_EQ(html.find('`'), std::string::npos);
  EXPECT_EQ(html.find("**"), std::string::npos);
  EXPECT_NE(html.find("(outcome <code>completed</code>)"), std::string::npos);
  std::size_t tables = 0;
  for (auto at = html.find("<table>"); at != std::string::npos; at = html.find("<table>", at + 1)) {
    ++tables;
    EXPECT_EQ(html.rfind("<div class=\"table-scroll", at), html.rfind("<div", at)) << at;
  }
  EXPECT_GE(tables, 3u);
  EXPECT_NE(html.find("td{white-space:nowrap}"), std::string::npos);
}

TEST_F(Report, FiguresComeBeforeTheTablesInBothRenderings) {
  const std::vector<fb::Plot> plots{{"plots/heatmap_policy__object.png", "per object", "cap"},
                                    {"plots/slip_by_policy.png", "slip", "slip cap"}};
  const auto d = fb::compute_report(dir_ / "r.sqlite");
  const auto md = fb::report_markdown(d, plots);
  const auto html = fb::report_html(d, plots);
  EXPECT_LT(md.find("](plots/slip_by_policy.png)"), md.find("| policy |")) << md;
  EXPECT_LT(md.find("## Outcomes per policy and swept axis"), md.find("## More plots"));
  EXPECT_LT(html.find("src=\"plots/slip_by_policy.png\""), html.find("<table>"));
  EXPECT_NE(html.find("<li><a href=\"#more-plots\">More plots</a></li>"), std::string::npos);
  EXPECT_NE(html.find("<h2 id=\"more-plots\">"), std::string::npos);
}

TEST(ReportDocument, InlineMarkdownBecomesEscapedHtml) {
  EXPECT_EQ(fb::markdown_inline_html("a `x<y` and **bold** & more"),
            "a <code>x&lt;y</code> and <b>bold</b> &amp; more");
  EXPECT_EQ(fb::markdown_inline_html("one ` alone, 2 * 3"), "one ` alone, 2 * 3");
  EXPECT_EQ(fb::markdown_inline_html("`**not bold**`"), "<code>**not bold**</code>");
}

TEST(ReportDocument, AnImageLinksToItsPageFromItsCaption) {
  fb::ReportDocument doc;
  doc.image("figures/trial-3/figure.png", "Trial 3", "Chosen `trial`.",
            "figures/trial-3/replay.html", "Open the 3-D replay");
  doc.image("plain.png", "Plain", "No page.");
  const std::string md = fb::render_markdown(doc);
  EXPECT_NE(md.find("[Open the 3-D replay](figures/trial-3/replay.html)"), std::string::npos) << md;
  const std::string html = fb::render_html(doc);
  EXPECT_NE(html.find("<figcaption>Chosen <code>trial</code>. <a "
                      "href=\"figures/trial-3/replay.html\">Open the 3-D replay</a></figcaption>"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<figcaption>No page.</figcaption>"), std::string::npos) << html;
}

TEST(ReportDocument, LongTablesScrollInABoxOfTheirOwn) {
  fb::ReportDocument doc;
  doc.title = "t";
  doc.table({"policy", "n"}, std::vector<std::vector<std::string>>(fb::kLongTableRows, {"p", "1"}));
  doc.table({"policy", "n"},
            std::vector<std::vector<std::string>>(fb::kLongTableRows + 1, {"p", "1"}));
  const auto html = fb::render_html(doc);
  const auto first = html.find("<div class=\"table-scroll\">");
  const auto second = html.find("<div class=\"table-scroll long\">");
  ASSERT_NE(first, std::string::npos);
  ASSERT_NE(second, std::string::npos);
  EXPECT_LT(first, second);
  EXPECT_NE(html.find("<td class=\"text\">p</td><td>1</td>"), std::string::npos);
}

TEST_F(Report, MissingPlotScriptIsAWarningNotAFailure) {
  fb::ReportOptions options;
  options.script = dir_ / "no-such-script.py";
  options.figures.enabled = false;  // fake trials: re-running them would run real physics
  fb::write_report(dir_ / "r.sqlite", dir_ / "out2", options);
  EXPECT_FALSE(options.plot_warning.empty());
  EXPECT_TRUE(fs::exists(dir_ / "out2" / "report.md"));
}

TEST(Progress, OneLinePerTenPercentWhenNotLive) {
  std::ostringstream out;
  fb::ProgressReporter p(out, false, 200);
  for (std::size_t done = 1; done <= 200; ++done) p.update(done, 0.1 * static_cast<double>(done));
  p.finish(200, 20.0);
  const auto text = out.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 10);
  EXPECT_EQ(text.find('\r'), std::string::npos);
  EXPECT_NE(text.find("20/200 (10 %)"), std::string::npos) << text;
  EXPECT_NE(text.find("200/200 (100 %)  10.00 trials/s  ETA 0 s"), std::string::npos) << text;
}

TEST(Progress, LiveRewritesOneLine) {
  std::ostringstream out;
  fb::ProgressReporter p(out, true, 4, 2);
  for (std::size_t done = 1; done <= 4; ++done) p.update(done, static_cast<double>(done));
  p.finish(4, 4.0);
  const auto text = out.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1);
  EXPECT_GE(std::count(text.begin(), text.end(), '\r'), 4);
  EXPECT_NE(text.find("(2 done before)"), std::string::npos);
  EXPECT_EQ(fb::ProgressReporter::format(1, 4, 0, 2.0), "1/4 (25 %)  0.50 trials/s  ETA 6 s");
}
