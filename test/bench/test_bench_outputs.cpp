// Runs the sht_bench binary on the first 10 frames of the bundled Bird2 with every built-in
// tracker and one --params entry, and checks every output file and its contents; then two
// sequence groups with a seed group and the status columns, a two-target folder with :TARGET,
// and refusals of bad input; the parameter files scripts/bench.sh names. Last, sht_track's
// per-frame log.
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "metrics.hpp"
#include "sht_tracker/params.hpp"
#include "params_io.hpp"
#include "sequence.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kBird2 = fs::path(SHT_TEST_DATA) / "sequences" / "Bird2";
const std::vector<std::string> kEntries = {"SHT",        "SHT-NSGS", "CSRT",  "KCF",
                                           "KCF-noloss", "MIL",      "MOSSE", "MedianFlow"};

fs::path tempRoot() {
  return fs::temp_directory_path() / ("sht_test_bench_" + std::to_string(::getpid()));
}

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> readLines(const fs::path& p) {
  std::vector<std::string> lines;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string f; std::getline(ss, f, sep);) out.push_back(f);
  return out;
}

// Runs sht_bench with `args`; returns the exit status, stderr in *err.
int runBench(const std::string& args, std::string* err) {
  const fs::path err_file = tempRoot() / "stderr.txt";
  fs::create_directories(tempRoot());
  const std::string cmd =
      std::string("'") + SHT_BENCH_BIN + "' " + args + " 2>'" + err_file.string() + "' >/dev/null";
  const int status = std::system(cmd.c_str());
  *err = readText(err_file);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class BenchRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(tempRoot());
    out_ = tempRoot() / "out";
    std::string err;
    status_ = runBench("--output '" + out_.string() +
                           "' --max-frames 10 --params 'SHT-NSGS=" + std::string(SHT_CONFIG_DIR) +
                           "/ablation_nsgs.yaml' --note 'gtest run' '" + kBird2.string() + "'",
                       &err);
    stderr_ = err;
  }
  static void TearDownTestSuite() { fs::remove_all(tempRoot()); }
  static fs::path out_;
  static int status_;
  static std::string stderr_;
};
fs::path BenchRun::out_;
int BenchRun::status_ = -1;
std::string BenchRun::stderr_;

}  // namespace

TEST_F(BenchRun, ProducesEveryFile) {
  ASSERT_EQ(status_, 0) << stderr_;
  std::vector<fs::path> files = {"BENCHMARK.md", "benchmark/success.png", "benchmark/precision.png",
                                 "benchmark/results.csv"};
  for (const std::string& e : kEntries) files.push_back(fs::path("raw") / "Bird2" / (e + ".csv"));
  for (const fs::path& f : files) {
    ASSERT_TRUE(fs::exists(out_ / f)) << f;
    EXPECT_GT(fs::file_size(out_ / f), 100u) << f;
  }
  // Progress lines went to stderr, one per finished run (not a terminal here).
  EXPECT_NE(stderr_.find("[100%] Bird2 / MedianFlow"), std::string::npos) << stderr_;
}

TEST_F(BenchRun, RawResultsHoldEveryFrameScoredByTheSharedCode) {
  ASSERT_EQ(status_, 0) << stderr_;
  std::vector<cv::Rect2d> truth;
  std::string error;
  ASSERT_TRUE(sht::readGroundTruth((kBird2 / "groundtruth_rect.txt").string(), &truth, &error));
  for (const std::string& e : kEntries) {
    const std::vector<std::string> lines = readLines(out_ / "raw" / "Bird2" / (e + ".csv"));
    ASSERT_EQ(lines.size(), 11u) << e;
    EXPECT_EQ(lines[0], "frame,x,y,w,h,iou,centre_error,ms,cpu_ms,lost,tracking");
    for (size_t i = 1; i < lines.size(); ++i) {
      const std::vector<std::string> f = split(lines[i], ',');
      ASSERT_EQ(f.size(), 11u) << e << ": " << lines[i];
      EXPECT_EQ(std::stoi(f[0]), int(i)) << e;
      const cv::Rect2d box(std::stod(f[1]), std::stod(f[2]), std::stod(f[3]), std::stod(f[4]));
      if (i == 1) {
        EXPECT_EQ(box, truth[0]) << e << ": frame 1 must be the init box";
      }
      // Boxes are written with 4 decimals, IoU with 4 and centre error with 3.
      EXPECT_NEAR(std::stod(f[5]), sht::iou(box, truth[i - 1]), 1e-4) << e << " frame " << i;
      EXPECT_NEAR(std::stod(f[6]), sht::centreError(box, truth[i - 1]), 1e-3)
          << e << " frame " << i;
      EXPECT_GE(std::stod(f[7]), 0.0) << e;
      EXPECT_GE(std::stod(f[8]), 0.0) << e;
      EXPECT_TRUE(f[9] == "0" || f[9] == "1") << e;
      EXPECT_TRUE(f[10] == "0" || f[10] == "1") << e;
      // Reporting tracking and reporting loss exclude each other.
      EXPECT_FALSE(f[9] == "1" && f[10] == "1") << e << ": " << lines[i];
    }
  }
}

TEST_F(BenchRun, ResultsTableAndReportCoverEveryTracker) {
  ASSERT_EQ(status_, 0) << stderr_;
  const std::vector<std::string> rows = readLines(out_ / "benchmark" / "results.csv");
  ASSERT_EQ(rows.size(), 1 + 2 * kEntries.size());  // header, Bird2 rows, ALL rows
  EXPECT_EQ(rows[0].rfind("group,sequence,tracker,frames,mean_iou,auc,precision20,centre_error,"
                          "iou_true_size,size_ratio,fps,ms_per_frame,cpu_ms_per_frame,lost_frames,"
                          "false_tracking,missed,",
                          0),
            0u);
  for (size_t i = 0; i < rows.size() - 1; ++i) {
    // Every tracker gives a box on these 10 frames: the size ratio is a positive number and
    // the overlap at the true size an IoU.
    std::vector<std::string> f;
    std::stringstream ss(rows[1 + i]);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    ASSERT_GE(f.size(), 10u) << rows[1 + i];
    EXPECT_GT(std::stod(f[9]), 0.0) << rows[1 + i];
    EXPECT_GE(std::stod(f[8]), 0.0) << rows[1 + i];
    EXPECT_LE(std::stod(f[8]), 1.0) << rows[1 + i];
  }
  // Without --group every sequence is in group "all", and the ALL rows are that group's.
  for (size_t i = 0; i < kEntries.size(); ++i) {
    EXPECT_EQ(rows[1 + i].rfind("all,Bird2," + kEntries[i] + ",10,", 0), 0u) << rows[1 + i];
    EXPECT_EQ(rows[1 + kEntries.size() + i].rfind("all,ALL," + kEntries[i] + ",10,", 0), 0u);
  }
  const std::string report = readText(out_ / "BENCHMARK.md");
  for (const char* needle :
       {"| SHT-NSGS |", "| MedianFlow |", "| KCF-noloss |", "Speed ratio SHT / CSRT",
        "## SHT per-stage times", "](benchmark/success.png)", "](benchmark/precision.png)",
        "gtest run", "cv::setNumThreads(0)", "### Size ratio (tracked side / true side",
        "### Mean IoU at the true size", "use_global_search=false", "| Bird2 | 10 | 720×400",
        "| Lost frames | False tracking | Missed |", "**False tracking** = of the frames reported",
        "### False tracking (share of the frames", "### Missed (share of the frames"}) {
    EXPECT_NE(report.find(needle), std::string::npos) << needle;
  }
  // One group: one overall table right under the heading, no per-group plots or headings.
  EXPECT_NE(report.find("## Overall\n\n| Tracker |"), std::string::npos);
  for (const char* absent : {"success_", "### All (", "**Mean all**", "## Over seeds"}) {
    EXPECT_EQ(report.find(absent), std::string::npos) << absent;
  }
  EXPECT_FALSE(fs::exists(out_ / "benchmark" / "seeds.csv"));
}

TEST_F(BenchRun, GlobalSearchStepsAddUpToTheSaliencyStage) {
  ASSERT_EQ(status_, 0) << stderr_;
  const std::string report = readText(out_ / "BENCHMARK.md");
  const size_t start = report.find("## Global search steps");
  ASSERT_NE(start, std::string::npos);
  const size_t end = report.find("\n## ", start + 1);
  const std::string section = report.substr(start, end - start);
  // SHT-NSGS has no global search, so no row.
  EXPECT_EQ(section.find("| SHT-NSGS |"), std::string::npos) << section;
  const size_t row = section.find("\n| SHT |");
  ASSERT_NE(row, std::string::npos) << section;
  const std::vector<std::string> cells =
      split(section.substr(row + 1, section.find('\n', row + 1) - row - 1), '|');
  // "", "SHT", pyramid, maps, regions, scoring, saliency, saliency_update, "".
  ASSERT_GE(cells.size(), 8u) << section;
  double steps = 0.0;
  for (size_t i = 2; i < 6; ++i) {
    const double v = std::stod(cells[i]);
    EXPECT_GT(v, 0.0) << "step " << i - 2 << " of " << section;
    steps += v;
  }
  const double saliency = std::stod(cells[6]);
  // The steps are timed inside the intervals that make up `saliency`: their sum is at most
  // it (plus the rounding of five 2-decimal cells) and misses only the bookkeeping between.
  EXPECT_LE(steps, saliency + 0.03) << section;
  EXPECT_GE(steps, 0.8 * saliency - 0.03) << section;
}

namespace {

const fs::path kJogging = fs::path(SHT_TEST_DATA) / "sequences" / "Jogging_occlusion";
const std::vector<std::string> kGroupEntries = {"SHT", "SHT-seed2", "CSRT", "KCF", "MOSSE"};

// A CSV file as rows of named cells.
struct Table {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  // The row with these values in the first three columns (group, sequence, tracker); empty if
  // none.
  std::map<std::string, std::string> find(const std::string& a, const std::string& b,
                                          const std::string& c) const {
    for (const auto& r : rows) {
      if (r.at(header[0]) == a && r.at(header[1]) == b && r.at(header[2]) == c) return r;
    }
    return {};
  }
};

Table readTable(const fs::path& p) {
  Table t;
  const std::vector<std::string> lines = readLines(p);
  if (lines.empty()) return t;
  t.header = split(lines[0], ',');
  for (size_t i = 1; i < lines.size(); ++i) {
    std::vector<std::string> f = split(lines[i], ',');
    f.resize(t.header.size());  // trailing empty stage cells
    std::map<std::string, std::string> row;
    for (size_t c = 0; c < t.header.size(); ++c) row[t.header[c]] = f[c];
    t.rows.push_back(row);
  }
  return t;
}

// Status counts recomputed from a raw per-frame CSV, by the report's definitions.
struct StatusCount {
  int tracking = 0, false_tracking = 0, overlapping = 0, missed = 0;
  void add(const StatusCount& o) {
    tracking += o.tracking;
    false_tracking += o.false_tracking;
    overlapping += o.overlapping;
    missed += o.missed;
  }
};

StatusCount countStatus(const fs::path& raw) {
  StatusCount c;
  const std::vector<std::string> lines = readLines(raw);
  for (size_t i = 2; i < lines.size(); ++i) {  // lines[1] is frame 1, the init frame
    const std::vector<std::string> f = split(lines[i], ',');
    const double iou = std::stod(f[5]);
    const bool tracking = f[10] == "1";
    if (tracking) {
      ++c.tracking;
      if (iou < 0.1) ++c.false_tracking;
    }
    if (iou >= 0.5) {
      ++c.overlapping;
      if (!tracking) ++c.missed;
    }
  }
  return c;
}

// A share as results.csv writes it: 4 decimals, "n/a" when nothing qualifies.
void expectShare(const std::string& cell, int num, int den, const std::string& what) {
  if (den == 0) {
    EXPECT_EQ(cell, "n/a") << what;
  } else {
    ASSERT_NE(cell, "n/a") << what;
    EXPECT_NEAR(std::stod(cell), double(num) / den, 0.6e-4) << what;
  }
}

// Two groups: dev = Bird2 and Bird2-late (Bird2's frames 21-50 as a sequence of their own),
// val = Jogging_occlusion (the runner hidden behind the pole on frames 21-25); 30 frames each;
// SHT with seeds 1 and 2 as a seed group beside CSRT, KCF and MOSSE; and --subgroup pair =
// Bird2-late and Jogging_occlusion, one sequence of each group (as drone within val).
class BenchGroups : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(tempRoot());
    const fs::path late = tempRoot() / "seqs" / "Bird2-late";
    fs::create_directories(late / "img");
    std::vector<cv::Rect2d> truth;
    std::string error;
    sht::readGroundTruth((kBird2 / "groundtruth_rect.txt").string(), &truth, &error);
    std::ofstream gt(late / "groundtruth_rect.txt");
    for (int k = 21; k <= 50 && k <= int(truth.size()); ++k) {
      char name[16], renamed[16];
      std::snprintf(name, sizeof(name), "%04d.jpg", k);
      std::snprintf(renamed, sizeof(renamed), "%04d.jpg", k - 20);
      fs::copy_file(kBird2 / "img" / name, late / "img" / renamed);
      const cv::Rect2d& b = truth[size_t(k - 1)];
      gt << b.x << "," << b.y << "," << b.width << "," << b.height << "\n";
    }
    gt.close();
    out_ = tempRoot() / "groups";
    status_ = runBench("--quiet --max-frames 30 --trackers SHT,CSRT,KCF,MOSSE --params "
                       "'SHT-seed2=" + std::string(SHT_CONFIG_DIR) + "/seeds/sht_seed2.yaml' "
                       "--seed-group SHT=SHT,SHT-seed2 --output '" + out_.string() +
                           "' --group dev '" + kBird2.string() + "' '" + late.string() +
                           "' --group val '" + kJogging.string() +
                           "' --subgroup pair=Jogging_occlusion,Bird2-late",
                       &stderr_);
  }
  static void TearDownTestSuite() { fs::remove_all(tempRoot()); }
  static fs::path out_;
  static int status_;
  static std::string stderr_;
  const std::vector<std::string> dev_ = {"Bird2", "Bird2-late"};
  const std::vector<std::string> val_ = {"Jogging_occlusion"};
  const std::vector<std::string> pair_ = {"Bird2-late", "Jogging_occlusion"};
};
fs::path BenchGroups::out_;
int BenchGroups::status_ = -1;
std::string BenchGroups::stderr_;

}  // namespace

TEST_F(BenchGroups, EveryGroupHasItsRowsAndAllIsTheMeanOverEverySequence) {
  ASSERT_EQ(status_, 0) << stderr_;
  const Table t = readTable(out_ / "benchmark" / "results.csv");
  ASSERT_GE(t.header.size(), 3u);
  EXPECT_EQ(t.header[0], "group");
  EXPECT_EQ(t.header[1], "sequence");
  // 3 sequences, each once under its --group, and 4 ALL rows (dev, val, pair, all) for each
  // of the 5 entries.
  ASSERT_EQ(t.rows.size(), 7 * kGroupEntries.size());
  const std::vector<std::string> all_seqs = {"Bird2", "Bird2-late", "Jogging_occlusion"};
  for (const std::string& e : kGroupEntries) {
    for (const std::string& seq : dev_) ASSERT_FALSE(t.find("dev", seq, e).empty()) << seq << e;
    ASSERT_FALSE(t.find("val", "Jogging_occlusion", e).empty()) << e;
    // Means over the sequences (dev's two, val's one, and all three: not the mean of the two
    // group means, which would weigh Jogging_occlusion 1/2 instead of 1/3).
    const struct {
      const char* group;
      std::vector<std::string> seqs;
    } groups[] = {{"dev", dev_}, {"val", val_}, {"pair", pair_}, {"all", all_seqs}};
    for (const auto& g : groups) {
      const auto all = t.find(g.group, "ALL", e);
      ASSERT_FALSE(all.empty()) << g.group << " " << e;
      for (const char* col : {"mean_iou", "auc", "precision20", "centre_error", "iou_true_size"}) {
        double mean = 0.0;
        for (const std::string& seq : g.seqs) {
          const char* group = seq == "Jogging_occlusion" ? "val" : "dev";
          mean += std::stod(t.find(group, seq, e).at(col)) / double(g.seqs.size());
        }
        // Cells have 4 decimals (centre error 2).
        const double tol = std::string(col) == "centre_error" ? 0.01 : 2e-4;
        EXPECT_NEAR(std::stod(all.at(col)), mean, tol) << g.group << " " << e << " " << col;
      }
      EXPECT_EQ(std::stoi(all.at("frames")), 30 * int(g.seqs.size())) << g.group << " " << e;
    }
  }
  // The all group's mean differs from the mean of the group means here, for at least one entry.
  bool differs = false;
  for (const std::string& e : kGroupEntries) {
    const double dev = std::stod(t.find("dev", "ALL", e).at("auc"));
    const double val = std::stod(t.find("val", "ALL", e).at("auc"));
    differs = differs || std::fabs(std::stod(t.find("all", "ALL", e).at("auc")) -
                                   (dev + val) / 2.0) > 1e-3;
  }
  EXPECT_TRUE(differs);

  const std::string report = readText(out_ / "BENCHMARK.md");
  for (const char* needle :
       {"### dev (2 sequences)", "### val (1 sequence)", "### All (3 sequences)",
        "](benchmark/success_dev.png)", "](benchmark/precision_val.png)",
        "](benchmark/success.png)",
        "| Groups | dev: Bird2, Bird2-late; val: Jogging_occlusion; pair: Bird2-late, "
        "Jogging_occlusion.",
        "stays in its group too and counts once in All", "### pair (2 sequences)",
        "](benchmark/success_pair.png)", "| Bird2 | dev | 30 |", "| Bird2-late | dev, pair | 30 |",
        "| Jogging_occlusion | val, pair | 30 |", "| **Mean dev** |", "| **Mean val** |",
        "| **Mean pair** |", "| **Mean all** |", "| **All frames dev** |",
        "| **All frames pair** |"}) {
    EXPECT_NE(report.find(needle), std::string::npos) << needle;
  }
  // The per-sequence tables list a subgroup's sequences again, in input order, above its mean.
  const size_t auc_table = report.find("### Success AUC");
  ASSERT_NE(auc_table, std::string::npos);
  const size_t mean_val = report.find("| **Mean val** |", auc_table);
  const size_t late_again = report.find("| Bird2-late |", mean_val);
  const size_t jogging_again = report.find("| Jogging_occlusion |", mean_val);
  const size_t mean_pair = report.find("| **Mean pair** |", mean_val);
  ASSERT_NE(mean_val, std::string::npos);
  EXPECT_LT(late_again, jogging_again);
  EXPECT_LT(jogging_again, mean_pair);
  EXPECT_NE(mean_pair, std::string::npos);
  for (const char* f : {"success.png", "precision.png", "success_dev.png", "precision_dev.png",
                        "success_val.png", "precision_val.png", "success_pair.png",
                        "precision_pair.png"}) {
    EXPECT_TRUE(fs::exists(out_ / "benchmark" / f)) << f;
  }
}

TEST_F(BenchGroups, StatusSharesFollowTheRawPerFrameStatus) {
  ASSERT_EQ(status_, 0) << stderr_;
  const Table t = readTable(out_ / "benchmark" / "results.csv");
  int sht_low_confidence = 0;  // SHT frames neither tracking nor lost
  for (const std::string& e : kGroupEntries) {
    std::map<std::string, StatusCount> pooled;
    for (const std::string seq : {"Bird2", "Bird2-late", "Jogging_occlusion"}) {
      const std::string group = seq == "Jogging_occlusion" ? "val" : "dev";
      const fs::path raw = out_ / "raw" / seq / (e + ".csv");
      const StatusCount c = countStatus(raw);
      const auto row = t.find(group, seq, e);
      ASSERT_FALSE(row.empty()) << seq << " " << e;
      expectShare(row.at("false_tracking"), c.false_tracking, c.tracking, seq + " " + e);
      expectShare(row.at("missed"), c.missed, c.overlapping, seq + " " + e);
      pooled[group].add(c);
      pooled["all"].add(c);
      if (seq != std::string("Bird2")) pooled["pair"].add(c);
      const std::vector<std::string> lines = readLines(raw);
      ASSERT_EQ(lines.size(), 31u);
      for (size_t i = 2; i < lines.size(); ++i) {
        const std::vector<std::string> f = split(lines[i], ',');
        // OpenCV: tracking is update()'s return value, the opposite of the loss flag.
        if (e == "CSRT" || e == "KCF" || e == "MOSSE") {
          EXPECT_NE(f[9], f[10]) << e << lines[i];
        }
        if (e == "SHT" && f[9] == "0" && f[10] == "0") ++sht_low_confidence;
      }
    }
    // Overall: pooled over the frames of the group's sequences.
    for (const auto& kv : pooled) {
      const auto row = t.find(kv.first, "ALL", e);
      ASSERT_FALSE(row.empty()) << kv.first << " " << e;
      expectShare(row.at("false_tracking"), kv.second.false_tracking, kv.second.tracking,
                  kv.first + " ALL " + e);
      expectShare(row.at("missed"), kv.second.missed, kv.second.overlapping,
                  kv.first + " ALL " + e);
    }
  }
  // The runner hidden behind the pole: SHT reports low confidence, which is not "tracking"
  // (and not loss).
  EXPECT_GT(sht_low_confidence, 0);
}

TEST_F(BenchGroups, SeedGroupAveragesTheEntriesPerGroupAgainstCsrt) {
  ASSERT_EQ(status_, 0) << stderr_;
  const Table t = readTable(out_ / "benchmark" / "results.csv");
  const Table seeds = readTable(out_ / "benchmark" / "seeds.csv");
  ASSERT_EQ(seeds.rows.size(), 4u);  // dev, val, pair, all
  const std::string report = readText(out_ / "BENCHMARK.md");
  const size_t section = report.find("## Over seeds");
  ASSERT_NE(section, std::string::npos);
  EXPECT_NE(report.find("### SHT over seeds 1, 2"), std::string::npos);
  EXPECT_EQ(report.find("**Not seeds alone:**"), std::string::npos);
  for (const std::string g : {"dev", "val", "pair", "all"}) {
    const double a = std::stod(t.find(g, "ALL", "SHT").at("auc"));
    const double b = std::stod(t.find(g, "ALL", "SHT-seed2").at("auc"));
    const double csrt = std::stod(t.find(g, "ALL", "CSRT").at("auc"));
    std::map<std::string, std::string> row;
    for (const auto& r : seeds.rows) {
      if (r.at("group") == g) row = r;
    }
    ASSERT_FALSE(row.empty()) << g;
    EXPECT_EQ(row.at("seed_group"), "SHT");
    EXPECT_EQ(row.at("entries"), "SHT;SHT-seed2");
    EXPECT_NEAR(std::stod(row.at("auc_mean")), (a + b) / 2.0, 2e-4) << g;
    EXPECT_NEAR(std::stod(row.at("auc_min")), std::min(a, b), 1e-4) << g;
    EXPECT_NEAR(std::stod(row.at("auc_max")), std::max(a, b), 1e-4) << g;
    EXPECT_NEAR(std::stod(row.at("csrt_auc")), csrt, 1e-4) << g;
    EXPECT_NEAR(std::stod(row.at("auc_mean_to_csrt")), (a + b) / 2.0 / csrt, 2e-3) << g;
    // The report's row: | group | sequences | **mean** | min | max | mIoU mean | CSRT | ratio |
    const size_t at = report.find("\n| " + std::string(g == "all" ? "All" : g) + " | ", section);
    ASSERT_NE(at, std::string::npos) << g;
    const std::vector<std::string> cells =
        split(report.substr(at + 1, report.find('\n', at + 1) - at - 1), '|');
    ASSERT_GE(cells.size(), 9u) << g;
    // The report prints the exact mean to 3 decimals, seeds.csv to 4: compare the numbers (a
    // string compare fails on double rounding, e.g. 0.80949 -> 0.8095 -> "0.810" against "0.809").
    const std::string cell = cells[3];
    ASSERT_EQ(cell.substr(0, 3), " **") << g;
    ASSERT_EQ(cell.substr(cell.size() - 3), "** ") << g;
    EXPECT_EQ(cell.find('.'), 4u) << cell;  // " **0.xxx** ": three decimals
    EXPECT_EQ(cell.size(), 11u) << cell;
    EXPECT_NEAR(std::stod(cell.substr(3)), std::stod(row.at("auc_mean")), 5.01e-4) << g;
  }
}

TEST(BenchTargets, ColonPicksOneTargetOfAMultiTargetFolder) {
  const fs::path seq = tempRoot() / "targets" / "Two";
  fs::remove_all(seq);
  fs::create_directories(seq / "img");
  std::ofstream g1(seq / "groundtruth_rect.1.txt"), g2(seq / "groundtruth_rect.2.txt");
  const std::vector<std::string> names = {"0001.jpg", "0002.jpg", "0003.jpg"};
  for (const std::string& n : names) fs::copy_file(kBird2 / "img" / n, seq / "img" / n);
  g1 << "82\t218\t69\t73\r\n86\t216\t69\t73\r\n90\t219\t69\t73";  // tabs, CRLF, no final newline
  g2 << "300,100,50,50\n302,100,50,50\n304,100,50,50\n";
  g1.close();
  g2.close();
  const fs::path out = tempRoot() / "targets_out";
  std::string err;
  ASSERT_EQ(runBench("--quiet --trackers MOSSE,KCF --output '" + out.string() + "' '" +
                         seq.string() + ":2'",
                     &err),
            0)
      << err;
  EXPECT_TRUE(fs::exists(out / "raw" / "Two-2" / "MOSSE.csv"));
  EXPECT_FALSE(fs::exists(out / "raw" / "Two-1"));
  const std::vector<std::string> lines = readLines(out / "raw" / "Two-2" / "KCF.csv");
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[1].rfind("1,300.0000,100.0000,50.0000,50.0000,1.0000,", 0), 0u) << lines[1];
  // Without :N every target runs.
  ASSERT_EQ(
      runBench("--quiet --trackers MOSSE --output '" + out.string() + "' '" + seq.string() + "'",
               &err),
      0)
      << err;
  EXPECT_TRUE(fs::exists(out / "raw" / "Two-1" / "MOSSE.csv"));
  fs::remove_all(tempRoot());
}

// --repeat 3: the report says how the runs were merged and that their boxes agree, and the
// boxes (raw CSV) are those of a single run.
TEST(BenchRepeat, RepeatedRunsAreComparedAndGiveTheBoxesOfOneRun) {
  const fs::path once = tempRoot() / "once", thrice = tempRoot() / "thrice";
  const std::string seq = " --max-frames 8 --trackers SHT,MOSSE '" + kBird2.string() + "'";
  std::string err;
  ASSERT_EQ(runBench("--quiet --output '" + once.string() + "'" + seq, &err), 0) << err;
  ASSERT_EQ(runBench("--quiet --repeat 3 --output '" + thrice.string() + "'" + seq, &err), 0)
      << err;
  const std::string report = readText(thrice / "BENCHMARK.md");
  EXPECT_NE(report.find("Every tracker ran 3 times on every sequence"), std::string::npos);
  EXPECT_NE(report.find("Boxes of the later runs against the first: identical for every tracker "
                        "and sequence"),
            std::string::npos);
  EXPECT_EQ(readText(once / "BENCHMARK.md").find("Every tracker ran"), std::string::npos);
  for (const std::string e : {"SHT", "MOSSE"}) {
    const std::vector<std::string> a = readLines(once / "raw" / "Bird2" / (e + ".csv"));
    const std::vector<std::string> b = readLines(thrice / "raw" / "Bird2" / (e + ".csv"));
    ASSERT_EQ(a.size(), 9u) << e;
    ASSERT_EQ(b.size(), a.size()) << e;
    for (size_t i = 1; i < a.size(); ++i) {
      // Columns up to centre_error are the boxes and their scores; the times differ.
      const std::vector<std::string> fa = split(a[i], ','), fb = split(b[i], ',');
      ASSERT_EQ(fa.size(), fb.size());
      for (size_t c = 0; c < 7; ++c) EXPECT_EQ(fa[c], fb[c]) << e << " frame " << i;
    }
  }
  fs::remove_all(tempRoot());
}

TEST(BenchRefusals, BadInputIsRefusedWithAMessage) {
  const std::string out = "--output '" + (tempRoot() / "bad").string() + "' ";
  const std::string bird = " '" + kBird2.string() + "'";
  struct Case {
    std::string args;
    std::string message;
    int status;  // 2: bad command line, 1: bad data
  };
  const std::vector<Case> cases = {
      {out + "'" + (tempRoot() / "no_such_sequence").string() + "'", "no frames", 1},
      {out + "'" + kBird2.string() + ":3'", "target 3 asked, folder has 1", 1},
      {out + "--trackers BOOSTING" + bird, "unknown tracker 'BOOSTING'", 2},
      {out + "--params nofile" + bird, "is not NAME=FILE.yaml", 2},
      {out + "--params X=/no/such.yaml" + bird, "cannot read parameter file '/no/such.yaml'", 2},
      {out + "--params CSRT=" + std::string(SHT_CONFIG_DIR) + "/ablation_nsm.yaml" + bird,
       "tracker name 'CSRT' given twice", 2},
      {out + "--max-frames 1" + bird, "--max-frames 1: expected a whole number in [2,", 2},
      {out + "--jobs 0" + bird, "--jobs 0: expected a whole number in [1, 16]", 2},
      {out + "--repeat 11" + bird, "--repeat 11: expected a whole number in [1, 10]", 2},
      {out + "--trackers none" + bird, "no trackers to run", 2},
      {"'" + kBird2.string() + "'", "give --output DIR", 2},
      {out + "--group all" + bird, "--group name 'all' is reserved", 2},
      {out + "--group dev --group val" + bird, "--group 'dev' has no sequences", 2},
      {out + "--group dev" + bird + " --group val", "--group 'val' has no sequences", 2},
      {out + bird + " --group dev" + bird, "comes before the first --group", 2},
      {out + "--group dev" + bird + " --group dev" + bird, "--group 'dev' given twice", 2},
      {out + "--seed-group SHT=SHT" + bird, "--seed-group SHT: needs at least two entries", 2},
      {out + "--seed-group SHT=SHT,CSRT" + bird, "'CSRT' is not an SHT entry", 2},
      {out + "--seed-group SHT=SHT,Nope" + bird, "no tracker entry 'Nope'", 2},
      {out + "--seed-group SHT" + bird, "is not BASE=NAME,NAME", 2},
      {out + "--subgroup x=Bird2" + bird, "--subgroup needs --group", 2},
      {out + "--group dev" + bird + " --subgroup x=Nope", "--subgroup x: no sequence 'Nope'", 2},
      {out + "--group dev" + bird + " --subgroup dev=Bird2", "group 'dev' given twice", 2},
      {out + "--group dev" + bird + " --subgroup all=Bird2", "name 'all' is reserved", 2},
      {out + "--group dev" + bird + " --subgroup x=Bird2,Bird2", "'Bird2' given twice", 2},
      {out + "--group dev" + bird + " --subgroup x", "is not NAME=SEQ,SEQ", 2},
      {out + "--group dev" + bird + " --subgroup x=", "--subgroup x: no sequences", 2},
  };
  for (const Case& c : cases) {
    std::string err;
    EXPECT_EQ(runBench(c.args, &err), c.status) << c.args << "\n" << err;
    EXPECT_NE(err.find(c.message), std::string::npos) << c.args << "\n" << err;
  }
  fs::remove_all(tempRoot());
}

// The parameter files scripts/bench.sh runs: every one loads and is valid; its SHT seed entries
// restate the defaults with seeds 2-5; config/paper.yaml switches every addition off.
TEST(BenchConfigs, EveryParameterFileOfTheScriptLoads) {
  const fs::path root = fs::path(SHT_CONFIG_DIR).parent_path();
  const std::string script = readText(root / "scripts" / "bench.sh");
  const std::regex file_re("config/[A-Za-z0-9_./-]+\\.yaml");
  std::set<std::string> files;
  for (auto it = std::sregex_iterator(script.begin(), script.end(), file_re);
       it != std::sregex_iterator(); ++it) {
    files.insert(it->str());
  }
  for (const char* f : {"config/paper.yaml", "config/seeds/sht_seed4.yaml",
                        "config/seeds/sht_seed5.yaml", "config/ablation_noscale.yaml"}) {
    EXPECT_EQ(files.count(f), 1u) << f;
  }
  for (const std::string& f : files) {
    sht::Params p;
    std::string error;
    ASSERT_TRUE(sht::loadParamsYaml((root / f).string(), &p, &error)) << error;
    const std::vector<std::string> problems = p.validate();
    EXPECT_TRUE(problems.empty()) << f << ": " << (problems.empty() ? "" : problems.front());
  }
  const sht::Params defaults;
  for (int seed = 2; seed <= 5; ++seed) {
    const std::string f = "config/seeds/sht_seed" + std::to_string(seed) + ".yaml";
    sht::Params p;
    std::string error;
    ASSERT_TRUE(sht::loadParamsYaml((root / f).string(), &p, &error)) << error;
    EXPECT_EQ(p.seed, seed) << f;
    for (const sht::ParamInfo& info : sht::paramTable()) {
      if (info.name != "seed") {
        EXPECT_EQ(info.read(p), info.read(defaults)) << f << " " << info.name;
      }
    }
  }
  sht::Params paper;
  std::string error;
  ASSERT_TRUE(sht::loadParamsYaml((root / "config" / "paper.yaml").string(), &paper, &error))
      << error;
  EXPECT_FALSE(paper.use_scale_filter);
  EXPECT_FALSE(paper.use_aspect_filter);
  EXPECT_FALSE(paper.use_mirror);
  EXPECT_FALSE(paper.dual_local_search);
  EXPECT_FALSE(paper.refine_mask_occlusion);
  EXPECT_FALSE(paper.refine_guard);
  EXPECT_EQ(paper.template_anchor, 0.0);
  EXPECT_EQ(paper.local_keep_last_share, 0.0);
  EXPECT_EQ(paper.recovery_share, 0.0);
  EXPECT_EQ(paper.jump_penalty, 0.0);
  EXPECT_EQ(paper.candidate_samples, 1);
  EXPECT_EQ(paper.saliency_size, 200);  // the paper's saliency frame, not the default's
  EXPECT_EQ(paper.motion_velocity_share, 0.0);  // a random walk, as the paper
  // The paper's three stages stay on.
  EXPECT_TRUE(paper.use_global_search);
  EXPECT_TRUE(paper.use_superpixel_matching);
  EXPECT_TRUE(paper.use_refinement);
}

// sht_track --log on the bundled Bird2 (L2-RLS + global search): the diagnostic columns
// truth_confidence and iou are there for every frame, in range, the iou column averages to the
// miou sht_track prints, and the boxes are the same as without --log (the diagnostic, which
// scores the ground truth with the model before each update, does not touch the track).
TEST(TrackLog, TruthConfidenceAndIouAreLoggedWithoutChangingTheTrack) {
  fs::create_directories(tempRoot());
  const fs::path with_log = tempRoot() / "with_log.txt", without = tempRoot() / "without.txt";
  const fs::path log = tempRoot() / "log.csv", stdout_file = tempRoot() / "stdout.txt";
  const std::string common = std::string("'") + SHT_TRACK_BIN + "' --sequence '" +
                             kBird2.string() + "' --quiet --params '" + SHT_CONFIG_DIR +
                             "/global_search_only.yaml' --output ";
  ASSERT_EQ(std::system((common + "'" + with_log.string() + "' --log '" + log.string() + "' >'" +
                         stdout_file.string() + "'")
                            .c_str()),
            0);
  ASSERT_EQ(std::system((common + "'" + without.string() + "' >/dev/null").c_str()), 0);
  EXPECT_EQ(readText(with_log), readText(without));

  const std::vector<std::string> lines = readLines(log);
  ASSERT_EQ(lines.size(), 100u);  // header + 99 frames
  const std::vector<std::string> header = split(lines[0], ',');
  const auto column = [&header](const std::string& name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const size_t tc_col = column("truth_confidence"), iou_col = column("iou");
  ASSERT_LT(tc_col, header.size());
  ASSERT_EQ(iou_col, tc_col + 1);
  EXPECT_EQ(header[header.size() - 3], "translation_psr");
  EXPECT_EQ(header[header.size() - 2], "translation_response");
  EXPECT_EQ(header.back(), "filter_psr");
  double iou_sum = 0.0;
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = split(lines[i], ',');
    ASSERT_EQ(f.size(), header.size()) << lines[i];
    const std::string& tc = f[tc_col];
    if (i == 1) {
      EXPECT_TRUE(tc.empty()) << "frame 1 is the init frame: nothing to score";
    } else {
      ASSERT_FALSE(tc.empty()) << lines[i];
      EXPECT_GT(std::stod(tc), 0.0) << lines[i];
      EXPECT_LE(std::stod(tc), 1.0) << lines[i];
    }
    const double iou = std::stod(f[iou_col]);
    EXPECT_GE(iou, 0.0);
    EXPECT_LE(iou, 1.0);
    iou_sum += iou;
  }
  const std::string out = readText(stdout_file);
  const size_t at = out.find("miou=");
  ASSERT_NE(at, std::string::npos) << out;
  EXPECT_NEAR(iou_sum / 99.0, std::stod(out.substr(at + 5)), 1e-4);
  fs::remove_all(tempRoot());
}

namespace {

// A folder with the bundled Jogging excerpt's first `frames` frames and both runners as OTB's
// two-target layout (groundtruth_rect.1.txt and .2.txt).
fs::path twoJoggers(int frames) {
  const fs::path seq = tempRoot() / "multi" / "Joggers";
  fs::remove_all(seq);
  fs::create_directories(seq / "img");
  for (int k = 1; k <= 2; ++k) {
    const std::vector<std::string> lines =
        readLines(kJogging / (k == 1 ? "groundtruth_rect.txt" : "groundtruth_rect.2.txt"));
    std::ofstream gt(seq / ("groundtruth_rect." + std::to_string(k) + ".txt"));
    for (int f = 0; f < frames; ++f) gt << lines.at(size_t(f)) << "\n";
  }
  for (int f = 1; f <= frames; ++f) {
    char name[16];
    std::snprintf(name, sizeof(name), "%04d.jpg", f);
    fs::copy_file(kJogging / "img" / name, seq / "img" / name);
  }
  return seq;
}

}  // namespace

// sht_track on a two-target folder tracks both at once: each target's boxes are those a run on
// its own ground-truth file gives, and the last line is the whole frame's.
TEST(TrackMulti, EveryTargetOfAFolderAtOnceGivesTheBoxesOfEachAlone) {
  const fs::path seq = twoJoggers(15);
  const fs::path out = tempRoot() / "multi" / "boxes.txt";
  const fs::path stdout_file = tempRoot() / "multi" / "stdout.txt";
  const std::string track =
      std::string("'") + SHT_TRACK_BIN + "' --quiet --sequence '" + seq.string() + "'";
  ASSERT_EQ(std::system((track + " --output '" + out.string() + "' --log '" +
                         (tempRoot() / "multi" / "log.csv").string() + "' >'" +
                         stdout_file.string() + "'").c_str()), 0);
  for (int k = 1; k <= 2; ++k) {
    const fs::path alone = tempRoot() / "multi" / ("alone." + std::to_string(k) + ".txt");
    ASSERT_EQ(std::system((track + " --groundtruth '" +
                           (seq / ("groundtruth_rect." + std::to_string(k) + ".txt")).string() +
                           "' --output '" + alone.string() + "' >/dev/null").c_str()), 0);
    const fs::path together = tempRoot() / "multi" / ("boxes." + std::to_string(k) + ".txt");
    ASSERT_TRUE(fs::exists(together));
    EXPECT_EQ(readLines(together).size(), 15u);
    EXPECT_EQ(readText(together), readText(alone)) << "target " << k;
    EXPECT_EQ(readLines(tempRoot() / "multi" / ("log." + std::to_string(k) + ".csv")).size(), 16u);
  }
  const std::vector<std::string> lines = readLines(stdout_file);
  ASSERT_GE(lines.size(), 3u);
  EXPECT_EQ(lines[lines.size() - 3].rfind("target=1 name=Joggers-1 frames=15 miou=", 0), 0u);
  EXPECT_EQ(lines[lines.size() - 2].rfind("target=2 name=Joggers-2 frames=15 miou=", 0), 0u);
  EXPECT_EQ(lines.back().rfind("targets=2 frames=15 miou=", 0), 0u) << lines.back();
  fs::remove_all(tempRoot());
}

// --multi-target: the report's section and multi_target.csv give 2 and 4 targets on the
// two-target folder and on a one-target folder (its target duplicated), with the boxes of
// every target equal to its boxes alone.
TEST(BenchMultiTarget, TwoAndFourTargetsAreTimedAgainstOneWithTheSameBoxes) {
  const fs::path seq = twoJoggers(8);
  const fs::path out = tempRoot() / "multi_out";
  std::string err;
  ASSERT_EQ(runBench("--quiet --trackers SHT --max-frames 8 --output '" + out.string() +
                         "' --multi-target '" + seq.string() + "' --multi-target '" +
                         kBird2.string() + "' '" + kBird2.string() + "'",
                     &err),
            0)
      << err;
  const std::vector<std::string> csv = readLines(out / "benchmark" / "multi_target.csv");
  ASSERT_EQ(csv.size(), 5u);  // header + (Joggers, Bird2) × (2, 4)
  const std::vector<std::string> header = split(csv[0], ',');
  EXPECT_EQ(header.front(), "sequence");
  EXPECT_EQ(header.back(), "same_boxes");
  const std::vector<std::string> expect = {"Joggers,352,288,\"Joggers-1,Joggers-2\",2,8,",
                                           "Joggers,352,288,\"Joggers-1,Joggers-2\",4,8,",
                                           "Bird2,720,400,\"Bird2\",2,8,",
                                           "Bird2,720,400,\"Bird2\",4,8,"};
  for (size_t i = 1; i < csv.size(); ++i) {
    EXPECT_EQ(csv[i].rfind(expect[i - 1], 0), 0u) << csv[i];
    EXPECT_EQ(csv[i].back(), '1') << "same boxes: " << csv[i];
    const std::vector<std::string> f = split(csv[i].substr(csv[i].find("\",") + 2), ',');
    ASSERT_EQ(f.size(), 7u) << csv[i];
    const double alone = std::stod(f[2]), multi = std::stod(f[3]), ratio = std::stod(f[4]);
    EXPECT_GT(alone, 0.0);
    EXPECT_GT(multi, alone) << "k targets cost more than one";  // k ≥ 2 trackers' own work
    EXPECT_NEAR(ratio, multi / alone, 1e-3 * ratio);
  }
  const std::string report = readText(out / "BENCHMARK.md");
  EXPECT_NE(report.find("## Several targets in one tracker"), std::string::npos);
  EXPECT_NE(report.find("- 2 targets: "), std::string::npos);
  EXPECT_NE(report.find("- 4 targets: "), std::string::npos);
  EXPECT_EQ(report.find("**no**"), std::string::npos);
  fs::remove_all(tempRoot());
}
