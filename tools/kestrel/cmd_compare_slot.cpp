// `kestrel compare` of a slot other than planning: the variants flown on the
// missions at every seed; per flight the slot's own figures, their
// statistics across seeds paired against the first variant. compare.csv (one
// row per flight), compare.json, compare_statistics.csv, box plots.
#include <fstream>
#include <iostream>
#include <sstream>
#include <variant>

#include "compare_slot.hpp"
#include "compare_statistics.hpp"

namespace kestrel::cli {
namespace {
// Every parameter of a variant as set (defaults filled in), for compare.json.
Json params_json(const Params& p) {
  Json j = Json::object();
  for (const auto& [key, value] : p.values()) std::visit([&, k = key](const auto& x) { j[k] = x; }, value);
  return j;
}
}  // namespace

int compare_slot(const CompareConfig& cfg, const PluginRegistry& reg, const std::string& out, bool plots) {
  const std::vector<SlotFigure> figures = slot_figures(cfg.slot);
  std::vector<std::string> labels;
  Json variants = Json::array();
  for (const auto& v : cfg.variants) {
    labels.push_back(v.label);
    variants.push_back({{"variant", v.label}, {"plugin", v.slot.plugin}, {"params", params_json(v.slot.params)}});
  }
  Json rows = Json::array();
  for (const Flight& f : fly_variants(cfg, reg, out)) rows.push_back(flight_row(f, figures));

  Json fig = Json::array();
  for (const SlotFigure& f : figures)
    fig.push_back({{"key", f.key}, {"summary", f.pointer}, {"unit", f.unit}, {"what", f.what},
                   {"failed_flight_is_inf", f.inf_on_failure}});
  Json result = {{"name", cfg.name}, {"config", cfg.file},  {"slot", cfg.slot},
                 {"variants", variants}, {"figures", fig}, {"flights", rows}};
  result["statistics"] = slot_statistics(rows, labels, figures);
  std::ofstream(out + "/compare.json") << result.dump(2, ' ', false, Json::error_handler_t::replace) << "\n";
  std::ofstream csv(out + "/compare.csv");
  write_flights_csv(rows, figures, csv);
  std::ostringstream st;
  write_statistics_csv(result["statistics"], st);
  std::ofstream(out + "/compare_statistics.csv") << st.str();

  std::cout << "\ncompare of the " << cfg.slot << " slot: " << labels.size() << " variants, " << rows.size()
            << " flights\n";
  print_slot_statistics(result["statistics"], figures, std::cout);
  std::cout << "  results in " << out << "/compare.csv, compare.json, compare_statistics.csv\n";
  if (plots) make_compare_plots(out);
  return 0;
}

}  // namespace kestrel::cli
