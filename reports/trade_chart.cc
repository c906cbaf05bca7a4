// The trade's chart (isu allocate --catalogue --plot, issue 36): every feasible combination's total
// cost against its binding target's floor ratio (what no calibration lowers, over the target), the
// front of the rows none beats on both, and the cheapest.
#include "allocate/trade.h"
#include "reports/report_charts.h"

namespace isu {

Chart trade_chart(const TradeOptions& options, const TradeResult& result) {
  const Catalogue& c = options.catalogue;
  Chart chart;
  chart.name = "trade-front";
  chart.title = "The trade: total cost against the binding target's floor";
  chart.xlabel = "binding target's floor / target (noise, quantization, laboratory)";
  chart.ylabel = "total cost" + (c.currency.empty() ? std::string() : " (" + c.currency + ")");
  chart.x_from_zero = chart.y_from_zero = true;
  Series all{"combinations that meet every target", {}, {}, true, 1};
  for (const TradeRow& r : result.rows)
    if (r.feasible) {
      all.x.push_back(r.binding_floor_ratio);
      all.y.push_back(r.total_cost);
    }
  Series front{"the front (none cheaper with a lower floor)", {}, {}, false, 2};
  for (std::size_t i : result.pareto) {
    const TradeRow& r = result.rows[i];
    front.x.push_back(r.binding_floor_ratio);
    front.y.push_back(r.total_cost);
    chart.labels.push_back({r.binding_floor_ratio, r.total_cost,
                            c.gyros[r.gyro].name + " + " + c.accelerometers[r.accelerometer].name + ", " + c.laboratories[r.laboratory].name,
                            r.binding_floor_ratio > 0.5});
  }
  chart.series.push_back(all);
  if (!front.x.empty()) chart.series.push_back(front);
  if (result.best) {
    const TradeRow& b = result.rows[*result.best];
    chart.series.push_back(Series{"the cheapest", {b.binding_floor_ratio}, {b.total_cost}, true, 3});
  }
  std::size_t infeasible = 0;
  for (const TradeRow& r : result.rows) infeasible += r.feasible ? 0 : 1;
  chart.caption = std::to_string(result.rows.size() - infeasible) + " of " + std::to_string(result.rows.size()) +
                  " combinations meet every target (" + std::to_string(infeasible) +
                  " do not and are left out); the floor is the binding target's part that no calibration lowers, at the row's alignment data time.";
  return chart;
}

}  // namespace isu
