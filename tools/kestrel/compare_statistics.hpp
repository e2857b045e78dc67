#pragma once
// The statistics block of `kestrel compare`: per variant, the success rate
// with its Wilson interval and medians with bootstrap intervals (failed tasks
// count as +inf); per variant against the first (the reference), per-problem
// paired differences. In compare.json, compare_statistics.csv and the table.
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "compare_runner.hpp"
#include "compare_stats.hpp"
#include "kestrel/types.hpp"

namespace kestrel::cli {

/// {"variants": [...], "paired": [...]}; infinite figures are null.
Json compare_statistics(const std::vector<CompareTask>& tasks, const std::vector<std::string>& variants);

/// Per mission and variant over the seeds flown: the success rate with its
/// Wilson interval and the median mission time (a failed mission: +inf).
/// `missions`: compare.json's "missions" rows (planner, mission, success,
/// mission_time_s).
Json mission_statistics(const Json& missions, const std::vector<std::string>& variants);

/// {"n", "median", "ci95"}; infinite values null.
Json median_json(const MedianEstimate& m);
/// {"pairs", "reference_better", "variant_better", "ties", "median_difference", "ci95", "sign_test_p"}.
Json paired_json(const PairedComparison& c);

/// Each variant against the first (the reference) on the items both have
/// (the same key in their maps): per figure, paired_json of the pairs
/// `pair(figure, reference item, variant item, &a, &b)` yields (false: that
/// pair is left out). [{"reference", "variant", <figure.key>: {...}}].
template <class Key, class Ptr, class Figures, class Pair>
Json paired_against_reference(const std::map<std::string, std::map<Key, Ptr>>& by_variant,
                              const std::vector<std::string>& variants, const Figures& figures, Pair pair) {
  Json paired = Json::array();
  if (variants.empty()) return paired;
  const std::map<Key, Ptr> none;
  const auto find = [&](const std::string& v) -> const std::map<Key, Ptr>& {
    const auto it = by_variant.find(v);
    return it == by_variant.end() ? none : it->second;
  };
  const auto& ref = find(variants.front());
  for (size_t i = 1; i < variants.size(); ++i) {
    const auto& other = find(variants[i]);
    Json j = {{"reference", variants.front()}, {"variant", variants[i]}};
    for (const auto& f : figures) {
      std::vector<double> a, b;
      for (const auto& [key, r] : ref) {
        const auto it = other.find(key);
        double x = 0, y = 0;
        if (it == other.end() || !pair(f, r, it->second, &x, &y)) continue;
        a.push_back(x);
        b.push_back(y);
      }
      j[f.key] = paired_json(compare_paired(a, b));
    }
    paired.push_back(j);
  }
  return paired;
}

/// One row per variant and figure (and per paired figure): a table for a
/// spreadsheet. "inf" where a figure is infinite. A slot compare's
/// "per_mission" blocks follow, their figures named "<mission>:<figure>".
void write_statistics_csv(const Json& statistics, std::ostream& out);

void print_statistics(const Json& statistics, std::ostream& out);

}  // namespace kestrel::cli
