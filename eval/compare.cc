#include "eval/compare.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "eval/metric_table.h"
#include "eval/summary_schema.h"

namespace pb::eval {
namespace {

// Which way `metric` improves, from the metric table; kNeither for counts
// and for names the table does not have (a summary of another version).
Better DirectionOf(const std::string& metric) {
  const MetricDef* def = FindMetric(metric);
  return def ? def->better : Better::kNeither;
}

const Json& MetricsOf(const Json& summary, const std::string& name) {
  if (!summary.is_object() || !summary.contains("schema") || summary["schema"] != kSummarySchema)
    throw InputError(name + ": not a prunebench summary (expected \"schema\": \"" +
                     std::string(kSummarySchema) + "\")");
  if (!summary.contains("metrics") || !summary["metrics"].is_object())
    throw InputError(name + ": missing object 'metrics'");
  return summary["metrics"];
}

double Value(const Json& metrics, const std::string& key, const std::string& name) {
  if (!metrics.contains(key) || metrics[key].is_null()) return std::nan("");
  if (!metrics[key].is_number())
    throw InputError(name + ": metrics." + key + " is not a number");
  return metrics[key].get<double>();
}

// The class-wide part of a tolerances file ('metrics' is read separately).
struct ToleranceFile {
  Tolerance rates{0.005, 0.0};
  Tolerance errors{0.0, 0.05};
  template <class A>
  void Visit(A& a) {
    a("rates", rates, "tolerance of metrics where higher is better (rates, accuracies)");
    a("errors", errors, "tolerance of metrics where lower is better (errors)");
  }
};

}  // namespace

Tolerances Tolerances::Load(const std::string& path) {
  ConfigDocument doc = LoadConfigDocument(path);
  Tolerances t;
  YAML::Node per_metric;
  if (doc.root.IsMap() && doc.root["metrics"]) {
    per_metric = YAML::Clone(doc.root["metrics"]);
    doc.root.remove("metrics");
  }
  const ToleranceFile f = ReadConfig<ToleranceFile>(doc);
  t.rates = f.rates;
  t.errors = f.errors;
  if (per_metric) {
    if (!per_metric.IsMap())
      throw InputError(path + ":" + std::to_string(per_metric.Mark().line + 1) +
                       ": 'metrics' must map metric names to {abs, rel}");
    for (const auto& kv : per_metric) {
      const std::string name = kv.first.as<std::string>();
      t.metrics[name] = ReadConfigNode<Tolerance>(kv.second, path, "metrics." + name);
    }
  }
  return t;
}

Tolerance Tolerances::For(const std::string& metric) const {
  const auto it = metrics.find(metric);
  if (it != metrics.end()) return it->second;
  return DirectionOf(metric) == Better::kHigher ? rates : errors;
}

bool Comparison::regressed() const {
  for (const auto& c : changes)
    if (c.verdict == "regressed" || c.verdict == "missing") return true;
  return false;
}

Comparison CompareSummaries(const Json& baseline, const Json& current, const Tolerances& tol,
                            const std::string& baseline_name, const std::string& current_name) {
  const Json& base = MetricsOf(baseline, baseline_name);
  const Json& cur = MetricsOf(current, current_name);
  Comparison out;
  for (const auto& [key, unused] : base.items()) {
    const Better better = DirectionOf(key);
    if (better == Better::kNeither) continue;
    MetricChange c;
    c.metric = key;
    c.baseline = Value(base, key, baseline_name);
    c.current = Value(cur, key, current_name);
    const Tolerance t = tol.For(key);
    c.allowed = std::isnan(c.baseline) ? 0.0 : std::max(t.abs, t.rel * std::abs(c.baseline));
    if (std::isnan(c.baseline)) {
      c.verdict = "ok";
    } else if (std::isnan(c.current)) {
      c.verdict = "missing";
    } else {
      const double worse = better == Better::kHigher ? c.baseline - c.current : c.current - c.baseline;
      c.verdict = worse > c.allowed + 1e-12 ? "regressed" : worse < -1e-12 ? "improved" : "ok";
    }
    out.changes.push_back(c);
  }
  return out;
}

std::string FormatComparison(const Comparison& c) {
  std::ostringstream os;
  int regressions = 0;
  char line[200];
  for (const auto& m : c.changes) {
    if (m.verdict == "ok") continue;
    regressions += m.verdict == "regressed" || m.verdict == "missing";
    auto num = [](double v) { return std::isnan(v) ? std::string("null") : FormatNumber(v); };
    std::snprintf(line, sizeof(line), "%-10s %-30s baseline %-12s current %-12s (allowed %s)\n",
                  m.verdict.c_str(), m.metric.c_str(), num(m.baseline).c_str(),
                  num(m.current).c_str(), FormatNumber(m.allowed).c_str());
    os << line;
  }
  os << (regressions ? std::to_string(regressions) + " regression(s)" : std::string("no regression"))
     << " in " << c.changes.size() << " metrics\n";
  return os.str();
}

}  // namespace pb::eval
