// sht_bench's CSV files: raw/<sequence>/<tracker>.csv (one run, per frame),
// benchmark/results.csv (every figure of the report's tables) and benchmark/seeds.csv (the seed
// groups). Each returns false when the file cannot be written.
#pragma once

#include <string>

#include "bench_results.hpp"

namespace sht {
namespace bench {

bool writeRawCsv(const std::string& path, const RunResult& r);
bool writeResultsCsv(const std::string& path, const BenchResults& r, const Summary& s);
bool writeSeedsCsv(const std::string& path, const BenchResults& r, const Summary& s);

}  // namespace bench
}  // namespace sht
