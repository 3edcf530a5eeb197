#include "stats/gate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "planner/base/csv.h"

#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "stats/report.h"

namespace rcap {
namespace {

// Sums counts per key, keeping first-seen order.
std::vector<GateCount> Pool(const std::vector<GateCount>& in) {
  std::vector<GateCount> out;
  std::map<std::string, std::size_t> at;
  for (const GateCount& c : in) {
    auto [it, fresh] = at.emplace(c.key, out.size());
    if (fresh) {
      out.push_back(c);
    } else {
      out[it->second].count.successes += c.count.successes;
      out[it->second].count.trials += c.count.trials;
    }
  }
  return out;
}

}  // namespace

bool GateResult::regressed() const {
  for (const GateRow& r : rows) {
    if (r.regressed) return true;
  }
  return false;
}

GateResult RegressionGate(const std::vector<GateCount>& baseline, const std::vector<GateCount>& current, double alpha) {
  if (!(alpha > 0.0 && alpha < 1.0)) throw std::invalid_argument("gate: alpha must be in (0, 1)");
  const std::vector<GateCount> base = Pool(baseline), now = Pool(current);
  bool anything = false;
  for (const GateCount& b : base) anything = anything || b.count.trials > 0;
  if (!anything) throw std::invalid_argument("gate: the baseline holds no executions: nothing to check against");
  GateResult result;
  for (const GateCount& b : base) {
    GateRow row;
    row.key = b.key;
    row.baseline = b.count;
    const GateCount* match = nullptr;
    for (const GateCount& c : now) {
      if (c.key == b.key) match = &c;
    }
    if (!match || (match->count.trials == 0 && b.count.trials > 0)) {
      row.missing = row.regressed = true;  // absent, or present without a single execution
    } else {
      row.current = match->count;
      if (row.baseline.trials > 0) {  // a baseline key without executions has nothing to compare
        const FisherExactResult f = FisherExactTest(row.current, row.baseline);  // A = current
        row.p_worse = f.p_less;
        row.log10_p_worse = f.log10_p_less;
        row.regressed = f.p_less < alpha;
      }
    }
    result.rows.push_back(row);
  }
  return result;
}

std::string FormatGateCounts(const std::vector<GateCount>& counts) {
  std::vector<GateCount> pooled;
  for (const GateCount& c : counts) {
    auto it = std::find_if(pooled.begin(), pooled.end(), [&](const GateCount& p) { return p.key == c.key; });
    if (it == pooled.end()) {
      pooled.push_back(c);
    } else {
      it->count.successes += c.count.successes;
      it->count.trials += c.count.trials;
    }
  }
  std::string out = "# rcap-stats gate counts: pooled successes per (scenario, method)\nkey,successes,trials\n";
  for (const GateCount& c : pooled) {
    out += c.key + "," + std::to_string(c.count.successes) + "," + std::to_string(c.count.trials) + "\n";
  }
  return out;
}

std::vector<GateCount> ReadGateCounts(const std::string& path) {
  const CsvTable t = ReadCsvFile(path);
  const int key = t.Column("key"), successes = t.Column("successes"), trials = t.Column("trials");
  std::vector<GateCount> out;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    GateCount c;
    c.key = t.rows[i][key];
    if (c.key.empty()) throw std::runtime_error(t.Where(i, key) + "empty key");
    const double k = t.Number(i, successes), n = t.Number(i, trials);
    if (k != std::floor(k) || k < 0) throw std::runtime_error(t.Where(i, successes) + "not a non-negative integer");
    if (n != std::floor(n) || n < k) throw std::runtime_error(t.Where(i, trials) + "not an integer >= successes");
    c.count.successes = static_cast<std::int64_t>(k);
    c.count.trials = static_cast<std::int64_t>(n);
    out.push_back(c);
  }
  return out;
}

std::string FormatGate(const GateResult& result, double alpha) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof(line), "%-24s %14s %14s %16s  %s\n", "scenario/method", "baseline", "current",
                "p (current worse)", "verdict");
  out << line;
  auto rate = [](const SuccessCount& c) {
    char b[64];
    if (c.trials == 0) return std::string("-");
    std::snprintf(b, sizeof(b), "%lld/%lld %.1f%%", static_cast<long long>(c.successes),
                  static_cast<long long>(c.trials), 100.0 * c.successes / c.trials);
    return std::string(b);
  };
  for (const GateRow& r : result.rows) {
    const std::string p = r.missing ? "-" : FormatProbability(r.p_worse, r.log10_p_worse);
    std::snprintf(line, sizeof(line), "%-24s %14s %14s %16s  %s\n", r.key.c_str(), rate(r.baseline).c_str(),
                  r.missing ? "missing" : rate(r.current).c_str(), p.c_str(), r.regressed ? "REGRESSED" : "ok");
    out << line;
  }
  for (const GateRow& r : result.rows) {
    if (!r.regressed) continue;
    out << "REGRESSION " << r.key << ": "
        << (r.missing ? std::string("missing from the current run (no executions of this key)")
                      : rate(r.baseline) + " -> " + rate(r.current) + " (one-sided Fisher p = " +
                            FormatProbability(r.p_worse, r.log10_p_worse) + " < alpha " + std::to_string(alpha) + ")")
        << "\n";
  }
  out << (result.regressed() ? "gate: FAILED\n" : "gate: passed (one-sided Fisher, alpha " + std::to_string(alpha) + ")\n");
  return out.str();
}

}  // namespace rcap
