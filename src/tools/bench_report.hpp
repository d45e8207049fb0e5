// sht_bench's Markdown report (BENCHMARK.md): overall tables and plots per group, the seed
// groups, the set-up, the per-sequence tables and SHT's stage times.
#pragma once

#include <string>

#include "bench_results.hpp"

namespace sht {
namespace bench {

std::string markdownReport(const BenchResults& r, const Summary& s);

}  // namespace bench
}  // namespace sht
