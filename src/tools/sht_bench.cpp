// sht_bench: runs SHT and OpenCV 4.6's trackers side by side on OTB sequences and writes a
// Markdown report, the OTB success and precision plots and the raw per-frame results.
//
//   sht_bench --output DIR [--params NAME=FILE.yaml ...] [--trackers LIST] [--max-frames N]
//             [--jobs N] [--repeat N] [--note TEXT] [--quiet]
//             [--seed-group BASE=NAME,NAME...] [--group NAME] SEQ_DIR[:TARGET]...
//             [--group NAME SEQ_DIR[:TARGET]...]... [--subgroup NAME=SEQ,SEQ...]
//             [--multi-target SEQ_DIR ...]
//
// OTB one-pass evaluation: every tracker starts from the first ground-truth box and is never
// re-initialised. Every tracker gets the same decoded frames, is timed the same way (init and
// update calls only) and is scored by the same code (metrics.hpp).
//
// The running (bench_run), the results and their aggregates (bench_results) and the writers
// (bench_csv, bench_report, bench_plot) live beside this file; here are the command line and
// the order of the steps.
#include <algorithm>
#include <chrono>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "bench_csv.hpp"
#include "bench_multi.hpp"
#include "bench_plot.hpp"
#include "bench_report.hpp"
#include "bench_results.hpp"
#include "bench_run.hpp"
#include "bench_trackers.hpp"
#include "params_io.hpp"
#include "sequence.hpp"

namespace fs = std::filesystem;
using namespace sht::bench;

namespace {


const char* kUsage =
    "usage: sht_bench --output DIR [--params NAME=FILE.yaml ...] [--trackers LIST]\n"
    "                 [--max-frames N] [--jobs N] [--repeat N] [--note TEXT] [--quiet]\n"
    "                 [--seed-group BASE=NAME,NAME...] [--group NAME] SEQ_DIR[:TARGET]...\n"
    "                 [--group NAME SEQ_DIR[:TARGET]...]... [--subgroup NAME=SEQ,SEQ...]\n"
    "  SEQ_DIR         OTB folder (img/ + groundtruth_rect.txt, or groundtruth_rect.N.txt for\n"
    "                  several targets, as Jogging); every target is run unless :TARGET (1-based)\n"
    "                  picks one, e.g. Jogging:1 for Jogging-1.\n"
    "  --output DIR    writes DIR/BENCHMARK.md, DIR/benchmark/{success,precision}.png,\n"
    "                  DIR/benchmark/results.csv and DIR/raw/<sequence>/<tracker>.csv\n"
    "  --group NAME    the sequences that follow, up to the next --group, form group NAME:\n"
    "                  the report and results.csv score every group apart and all together,\n"
    "                  with plots benchmark/{success,precision}_NAME.png. With --group, every\n"
    "                  sequence must follow one; without, all sequences are one group\n"
    "  --subgroup NAME=SEQ,SEQ...  (may be repeated) one more group of sequences already\n"
    "                  given, by their names (e.g. Jogging-1): scored apart like a --group,\n"
    "                  while each sequence stays in its --group too (e.g. drone within val)\n"
    "  --seed-group B=N,N...  SHT entries (the same parameters but the seed) summarised as B:\n"
    "                  success AUC mean, min and max over them per group, and the mean's ratio\n"
    "                  to CSRT's AUC (benchmark/seeds.csv); may be given several times\n"
    "  --params N=F    adds an SHT entry called N with the parameters of YAML file F\n"
    "                  (flat name: value map, e.g. use_global_search: false)\n"
    "  --trackers L    comma-separated built-in entries (default all: SHT,CSRT,KCF,KCF-noloss,\n"
    "                  MIL,MOSSE,MedianFlow; 'none' for only the --params entries)\n"
    "  --max-frames N  use at most the first N frames of each sequence (N >= 2)\n"
    "  --jobs N        trackers run at once on a sequence (default 1: timings least disturbed)\n"
    "  --repeat N      runs every tracker N times on every sequence (default 1), in N rounds\n"
    "                  over the trackers; the times are those of the run with the least CPU\n"
    "                  time, and the boxes of the N runs must be identical (reported)\n"
    "  --note TEXT     a line for the report header (e.g. the generating script and commit)\n"
    "  --quiet         no progress bar\n"
    "  --multi-target SEQ_DIR  (may be repeated) the cost of 2 and 4 targets in one\n"
    "                  sht::MultiTracker (the first SHT entry's parameters) against each alone:\n"
    "                  the folder's ground-truth targets, or its one target duplicated\n"
    "                  (report section, benchmark/multi_target.csv)\n"
    "All frames of a sequence are decoded before any tracker runs; decoding is not timed.\n";

struct Options {
  std::string output;
  std::vector<std::string> inputs;
  std::vector<std::string> param_entries;  // NAME=FILE
  std::string trackers;                    // "" = all built-ins
  int max_frames = 0;
  int jobs = 1;
  int repeat = 1;
  std::string note;
  bool quiet = false;
  std::vector<std::string> input_groups;  // --group in force for inputs[i] ("" before any)
  std::vector<std::string> group_order;   // --group names in command-line order
  std::vector<std::string> seed_groups;   // BASE=NAME,NAME...
  std::vector<std::string> subgroups;     // NAME=SEQ,SEQ...
  std::vector<std::string> multi_target;  // --multi-target folders
};

bool isDirectory(const std::string& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

bool validName(const std::string& n) {
  if (n.empty() || n.size() > 40) return false;
  for (char c : n) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.' &&
        c != '+') {
      return false;
    }
  }
  return true;
}

[[noreturn]] void fail(const std::string& message, int code = 2) {
  std::cerr << "sht_bench: " << message << "\n";
  std::exit(code);
}

Options parseArgs(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << kUsage;
        fail(a + " needs a value");
      }
      return argv[++i];
    };
    auto number = [&](const std::string& text, int lo, int hi) {
      char* end = nullptr;
      const long v = std::strtol(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || v < lo || v > hi) {
        fail(a + " " + text + ": expected a whole number in [" + std::to_string(lo) + ", " +
             std::to_string(hi) + "]");
      }
      return int(v);
    };
    if (a == "--output")
      o.output = next();
    else if (a == "--params")
      o.param_entries.push_back(next());
    else if (a == "--trackers")
      o.trackers = next();
    else if (a == "--max-frames")
      o.max_frames = number(next(), 2, 1000000);
    else if (a == "--jobs")
      o.jobs = number(next(), 1, 16);
    else if (a == "--repeat")
      o.repeat = number(next(), 1, 10);
    else if (a == "--note")
      o.note = next();
    else if (a == "--quiet")
      o.quiet = true;
    else if (a == "--seed-group")
      o.seed_groups.push_back(next());
    else if (a == "--subgroup")
      o.subgroups.push_back(next());
    else if (a == "--multi-target") {
      o.multi_target.push_back(next());
      if (!isDirectory(o.multi_target.back())) {
        fail("--multi-target '" + o.multi_target.back() + "' is not a folder", 1);
      }
    }
    else if (a == "--group") {
      const std::string name = next();
      if (!validName(name)) {
        fail("--group name '" + name + "' must be 1-40 letters, digits or - _ . +");
      }
      std::string lower = name;
      for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
      if (lower == "all") fail("--group name '" + name + "' is reserved for every sequence");
      // A group is one run of arguments, so that the tables can list it as one block.
      if (std::find(o.group_order.begin(), o.group_order.end(), name) != o.group_order.end()) {
        fail("--group '" + name + "' given twice");
      }
      if (!o.group_order.empty() &&
          (o.input_groups.empty() || o.input_groups.back() != o.group_order.back())) {
        fail("--group '" + o.group_order.back() + "' has no sequences");
      }
      o.group_order.push_back(name);
    } else if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << kUsage;
      fail("unknown option '" + a + "'");
    } else {
      o.inputs.push_back(a);
      o.input_groups.push_back(o.group_order.empty() ? "" : o.group_order.back());
    }
  }
  if (o.output.empty() || o.inputs.empty()) {
    std::cerr << kUsage;
    fail("give --output DIR and at least one SEQ_DIR");
  }
  if (!o.subgroups.empty() && o.group_order.empty()) {
    fail("--subgroup needs --group: a subgroup's sequences stay in their groups");
  }
  if (!o.group_order.empty()) {
    if (o.input_groups.front().empty()) {
      fail("'" + o.inputs.front() + "' comes before the first --group: with --group, every "
           "sequence belongs to one");
    }
    if (o.input_groups.back() != o.group_order.back()) {
      fail("--group '" + o.group_order.back() + "' has no sequences");
    }
  }
  return o;
}

std::vector<TrackerSpec> buildSpecs(const Options& o) {
  std::vector<TrackerSpec> specs;
  std::string error;
  std::vector<std::string> names;
  if (o.trackers.empty()) {
    names = sht::bench::builtinTrackerNames();
  } else if (o.trackers != "none") {
    std::stringstream ss(o.trackers);
    std::string n;
    while (std::getline(ss, n, ',')) {
      if (!n.empty()) names.push_back(n);
    }
  }
  for (const std::string& n : names) {
    TrackerSpec s;
    if (!sht::bench::builtinTracker(n, &s, &error)) fail("--trackers: " + error);
    specs.push_back(s);
  }
  // --params entries go right after the default SHT (or first when there is none).
  size_t insert_at = 0;
  for (size_t i = 0; i < specs.size(); ++i) {
    if (specs[i].kind == TrackerKind::kSht) insert_at = i + 1;
  }
  for (const std::string& entry : o.param_entries) {
    const size_t eq = entry.find('=');
    if (eq == std::string::npos) fail("--params '" + entry + "' is not NAME=FILE.yaml");
    TrackerSpec s;
    s.name = entry.substr(0, eq);
    s.kind = TrackerKind::kSht;
    s.params_file = entry.substr(eq + 1);
    if (!validName(s.name)) {
      fail("--params name '" + s.name + "' must be 1-40 letters, digits or - _ . +");
    }
    if (!sht::loadParamsYaml(s.params_file, &s.params, &error)) fail("--params: " + error);
    const std::vector<std::string> problems = s.params.validate();
    if (!problems.empty()) fail("--params " + s.params_file + ": parameter " + problems.front());
    s.description = "sht::Tracker with " + fs::path(s.params_file).filename().string();
    specs.insert(specs.begin() + long(insert_at++), s);
  }
  std::set<std::string> seen;
  for (const TrackerSpec& s : specs) {
    if (!seen.insert(s.name).second) fail("tracker name '" + s.name + "' given twice");
  }
  if (specs.empty()) fail("no trackers to run (--trackers none and no --params)");
  return specs;
}

// Loads SEQ_DIR[:TARGET] into sequences with ground truth (frames not decoded yet);
// *groups gets the --group of each sequence ("" without --group).
std::vector<sht::Sequence> loadInputs(const Options& o, std::vector<std::string>* groups) {
  std::vector<sht::Sequence> out;
  std::set<std::string> names;
  groups->clear();
  for (size_t ii = 0; ii < o.inputs.size(); ++ii) {
    const std::string& input = o.inputs[ii];
    std::string dir = input;
    int target = 0;
    const size_t colon = input.rfind(':');
    if (!isDirectory(input) && colon != std::string::npos && colon + 1 < input.size() &&
        input.find_first_not_of("0123456789", colon + 1) == std::string::npos) {
      dir = input.substr(0, colon);
      target = std::atoi(input.c_str() + colon + 1);
    }
    std::vector<sht::Sequence> seqs;
    std::string error;
    if (!sht::loadSequences(dir, "", &seqs, &error)) fail(error, 1);
    if (target > 0) {
      if (target > int(seqs.size())) {
        fail("'" + input + "': target " + std::to_string(target) + " asked, folder has " +
                 std::to_string(seqs.size()),
             1);
      }
      seqs = {seqs[size_t(target - 1)]};
    } else if (colon != std::string::npos && dir != input) {
      fail("'" + input + "': targets are numbered from 1", 1);
    }
    for (sht::Sequence& s : seqs) {
      if (s.groundtruth.empty()) fail("'" + dir + "' has no groundtruth_rect*.txt", 1);
      if (!sht::validBox(s.groundtruth.front())) {
        fail(s.name + ": the first ground-truth box is not a box with positive size", 1);
      }
      size_t n = std::min(s.frames.size(), s.groundtruth.size());
      if (s.frames.size() != s.groundtruth.size()) {
        std::cerr << "sht_bench: " << s.name << ": " << s.frames.size() << " frames, "
                  << s.groundtruth.size() << " boxes; using the first " << n << "\n";
      }
      if (o.max_frames > 0) n = std::min(n, size_t(o.max_frames));
      if (n < 2) fail(s.name + ": needs at least 2 frames with ground truth", 1);
      s.frames.resize(n);
      s.groundtruth.resize(n);
      if (!names.insert(s.name).second) fail("sequence '" + s.name + "' given twice", 1);
      out.push_back(std::move(s));
      groups->push_back(o.input_groups[ii]);
    }
  }
  return out;
}

// The --group groups in command-line order, the --subgroup groups, then "all" (every
// sequence). `seq_groups` holds the --group of each loaded sequence.
std::vector<Group> buildGroups(const Options& o, const std::vector<sht::Sequence>& seqs,
                               const std::vector<std::string>& seq_groups) {
  std::vector<Group> groups;
  for (const std::string& name : o.group_order) {
    Group g;
    g.name = name;
    for (size_t si = 0; si < seq_groups.size(); ++si) {
      if (seq_groups[si] == name) g.seqs.push_back(si);
    }
    groups.push_back(g);
  }
  // --subgroup NAME=SEQ,SEQ...: loaded sequences by name, each in its --group as well.
  for (const std::string& entry : o.subgroups) {
    const size_t eq = entry.find('=');
    if (eq == std::string::npos) fail("--subgroup '" + entry + "' is not NAME=SEQ,SEQ...");
    Group g;
    g.name = entry.substr(0, eq);
    g.subset = true;
    if (!validName(g.name)) {
      fail("--subgroup name '" + g.name + "' must be 1-40 letters, digits or - _ . +");
    }
    std::string lower = g.name;
    for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (lower == "all") fail("--subgroup name '" + g.name + "' is reserved for every sequence");
    for (const Group& other : groups) {
      if (other.name == g.name) fail("group '" + g.name + "' given twice");
    }
    std::stringstream ss(entry.substr(eq + 1));
    for (std::string n; std::getline(ss, n, ',');) {
      if (n.empty()) continue;
      size_t si = 0;
      while (si < seqs.size() && seqs[si].name != n) ++si;
      if (si == seqs.size()) fail("--subgroup " + g.name + ": no sequence '" + n + "'");
      if (std::find(g.seqs.begin(), g.seqs.end(), si) != g.seqs.end()) {
        fail("--subgroup " + g.name + ": '" + n + "' given twice");
      }
      g.seqs.push_back(si);
    }
    if (g.seqs.empty()) fail("--subgroup " + g.name + ": no sequences");
    std::sort(g.seqs.begin(), g.seqs.end());  // input order, as a --group
    groups.push_back(g);
  }
  Group all;
  all.name = "all";
  all.all = true;
  for (size_t si = 0; si < seq_groups.size(); ++si) all.seqs.push_back(si);
  groups.push_back(all);
  return groups;
}

// --seed-group BASE=NAME,NAME...: every NAME an SHT entry, at least two, none twice.
std::vector<SeedGroup> buildSeedGroups(const Options& o, const std::vector<TrackerSpec>& specs) {
  std::vector<SeedGroup> out;
  std::set<std::string> bases;
  for (const std::string& entry : o.seed_groups) {
    const size_t eq = entry.find('=');
    if (eq == std::string::npos) fail("--seed-group '" + entry + "' is not BASE=NAME,NAME...");
    SeedGroup g;
    g.base = entry.substr(0, eq);
    if (!validName(g.base)) {
      fail("--seed-group name '" + g.base + "' must be 1-40 letters, digits or - _ . +");
    }
    if (!bases.insert(g.base).second) fail("--seed-group '" + g.base + "' given twice");
    std::stringstream ss(entry.substr(eq + 1));
    for (std::string n; std::getline(ss, n, ',');) {
      if (n.empty()) continue;
      size_t ti = 0;
      while (ti < specs.size() && specs[ti].name != n) ++ti;
      if (ti == specs.size()) fail("--seed-group " + g.base + ": no tracker entry '" + n + "'");
      if (specs[ti].kind != TrackerKind::kSht) {
        fail("--seed-group " + g.base + ": '" + n + "' is not an SHT entry");
      }
      if (std::find(g.entries.begin(), g.entries.end(), ti) != g.entries.end()) {
        fail("--seed-group " + g.base + ": '" + n + "' given twice");
      }
      g.entries.push_back(ti);
    }
    if (g.entries.size() < 2) fail("--seed-group " + g.base + ": needs at least two entries");
    out.push_back(g);
  }
  return out;
}

// Creates DIR/benchmark and DIR/raw.
void makeOutputFolders(const std::string& output) {
  const fs::path out_dir(output);
  std::error_code ec;
  fs::create_directories(out_dir / "benchmark", ec);
  fs::create_directories(out_dir / "raw", ec);
  if (!isDirectory((out_dir / "benchmark").string()) || !isDirectory((out_dir / "raw").string())) {
    fail("cannot create output folders under '" + output + "'", 1);
  }
}

// Runs every tracker on every sequence, writing each sequence's raw CSVs when it is done.
void runAll(const Options& opt, BenchResults* r) {
  long total_frames = 0;
  for (const sht::Sequence& s : r->seqs) total_frames += long(s.frames.size());
  Progress progress(total_frames * long(r->specs.size()) * opt.repeat, opt.quiet);
  r->load_at_start = loadAverage();
  const size_t ns = r->seqs.size();
  r->runs.resize(ns);
  r->frame_sizes.resize(ns);
  r->decode_ms.assign(ns, 0.0);
  const fs::path raw_dir = fs::path(opt.output) / "raw";
  for (size_t si = 0; si < ns; ++si) {
    std::string error;
    if (!runSequence(r->specs, r->seqs[si], opt.jobs, opt.repeat, &progress, &r->runs[si],
                     &r->frame_sizes[si], &r->decode_ms[si], &error)) {
      fail(error, 1);
    }
    std::error_code ec;
    fs::create_directories(raw_dir / r->seqs[si].name, ec);
    for (size_t ti = 0; ti < r->specs.size(); ++ti) {
      const fs::path p = raw_dir / r->seqs[si].name / (r->specs[ti].name + ".csv");
      if (!writeRawCsv(p.string(), r->runs[si][ti])) fail("cannot write '" + p.string() + "'", 1);
    }
  }
  progress.close();
  r->wall_s = progress.elapsedSeconds();
  r->load_at_end = loadAverage();
}

// --multi-target: 2 and 4 targets on each folder with the first SHT entry's parameters.
std::vector<MultiCost> runMultiTarget(const Options& opt, const std::vector<TrackerSpec>& specs) {
  std::vector<MultiCost> costs;
  if (opt.multi_target.empty()) return costs;
  const auto sht_spec = std::find_if(specs.begin(), specs.end(),
                                     [](const TrackerSpec& t) { return t.kind == TrackerKind::kSht; });
  if (sht_spec == specs.end()) fail("--multi-target needs an SHT entry");
  for (const std::string& dir : opt.multi_target) {
    std::vector<sht::Sequence> seqs;
    std::string error;
    if (!sht::loadSequences(dir, "", &seqs, &error)) fail(error, 1);
    for (sht::Sequence& s : seqs) {
      if (s.groundtruth.empty()) fail("'" + dir + "' has no groundtruth_rect*.txt", 1);
      if (opt.max_frames > 0 && s.frames.size() > size_t(opt.max_frames)) {
        s.frames.resize(size_t(opt.max_frames));
      }
    }
    if (!opt.quiet) std::cerr << "sht_bench: several targets on " << dir << "\n";
    if (!measureMultiTarget(sht_spec->params, seqs, {2, 4}, opt.repeat, &costs, &error)) {
      fail("--multi-target " + dir + ": " + error, 1);
    }
  }
  return costs;
}

// results.csv, seeds.csv, the plots and BENCHMARK.md.
void writeOutputs(const Options& opt, const BenchResults& r, const Summary& s,
                  const std::vector<MultiCost>& multi) {
  const fs::path out_dir(opt.output);
  const fs::path plot_dir = out_dir / "benchmark";
  const fs::path results = plot_dir / "results.csv";
  if (!writeResultsCsv(results.string(), r, s)) fail("cannot write '" + results.string() + "'", 1);
  std::string failed;
  if (!writeGroupPlots(plot_dir.string(), r, s, &failed)) fail("cannot write " + failed, 1);
  if (!r.seed_groups.empty()) {
    const fs::path seeds = plot_dir / "seeds.csv";
    if (!writeSeedsCsv(seeds.string(), r, s)) fail("cannot write '" + seeds.string() + "'", 1);
  }
  const fs::path report = out_dir / "BENCHMARK.md";
  {
    std::ofstream out(report);
    out << markdownReport(r, s) << multiTargetSection(multi);
    if (!out) fail("cannot write '" + report.string() + "'", 1);
  }
  if (!multi.empty()) {
    const fs::path csv = plot_dir / "multi_target.csv";
    if (!writeMultiTargetCsv(csv.string(), multi)) fail("cannot write '" + csv.string() + "'", 1);
  }
  std::cerr << "sht_bench: wrote " << report.string() << " in " << formatDuration(r.wall_s)
            << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parseArgs(argc, argv);
  BenchResults r;
  r.specs = buildSpecs(opt);
  r.seed_groups = buildSeedGroups(opt, r.specs);
  r.seqs = loadInputs(opt, &r.seq_groups);
  r.groups = buildGroups(opt, r.seqs, r.seq_groups);
  r.jobs = opt.jobs;
  r.repeat = opt.repeat;
  r.note = opt.note;
  makeOutputFolders(opt.output);
  // Every tracker on the calling thread only: OpenCV's pool costs more than it gains on these
  // image sizes, and one core per tracker keeps the comparison fair.
  cv::setNumThreads(0);
  runAll(opt, &r);
  const auto multi_start = std::chrono::steady_clock::now();
  const std::vector<MultiCost> multi = runMultiTarget(opt, r.specs);
  if (!multi.empty()) {  // the report's wall time and load then cover the multi-target runs too
    r.wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - multi_start).count();
    r.load_at_end = loadAverage();
  }
  writeOutputs(opt, r, summarise(r), multi);
  return 0;
}
