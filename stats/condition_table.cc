#include "stats/condition_table.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "planner/base/csv.h"
#include "stats/report.h"

namespace rcap {
namespace {

int IndexOf(const std::vector<std::string>& v, const std::string& x) {
  const auto it = std::find(v.begin(), v.end(), x);
  return it == v.end() ? -1 : static_cast<int>(it - v.begin());
}

std::string Percent(const SuccessCount& c) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%lld/%lld (%.1f %%)", static_cast<long long>(c.successes),
                static_cast<long long>(c.trials), 100.0 * static_cast<double>(c.successes) / static_cast<double>(c.trials));
  return buf;
}

struct RowP {
  bool valid = false;
  FisherExactResult fisher;
};

RowP Compare(const SuccessCount& method, const SuccessCount& reference) {
  RowP r;
  if (method.trials == 0 || reference.trials == 0) return r;
  r.valid = true;
  r.fisher = FisherExactTest(method, reference);
  return r;
}

}  // namespace

SuccessCount ConditionTable::Pooled(std::size_t method) const {
  SuccessCount total;
  for (const SuccessCount& c : counts.at(method)) {
    total.successes += c.successes;
    total.trials += c.trials;
  }
  return total;
}

int ConditionTable::MethodIndex(const std::string& method) const { return IndexOf(methods, method); }

ConditionTable TabulateTrials(const std::vector<Trial>& trials, const std::vector<std::string>& condition_order,
                              const std::vector<std::string>& method_order) {
  if (trials.empty()) throw std::invalid_argument("no trials to tabulate");
  ConditionTable t;
  t.conditions = condition_order;
  t.methods = method_order;
  for (const Trial& trial : trials) {
    if (trial.method.empty() || trial.condition.empty()) {
      throw std::invalid_argument("a trial has an empty method or condition name");
    }
    if (IndexOf(t.methods, trial.method) < 0) t.methods.push_back(trial.method);
    if (IndexOf(t.conditions, trial.condition) < 0) t.conditions.push_back(trial.condition);
  }
  t.friction.assign(t.conditions.size(), std::numeric_limits<double>::quiet_NaN());
  t.counts.assign(t.methods.size(), std::vector<SuccessCount>(t.conditions.size()));
  for (const Trial& trial : trials) {
    SuccessCount& c = t.counts[IndexOf(t.methods, trial.method)][IndexOf(t.conditions, trial.condition)];
    c.trials += 1;
    c.successes += trial.success;
  }
  return t;
}

std::vector<Trial> ReadTrialLog(const std::string& path) {
  const CsvTable csv = ReadCsvFile(path);
  const int method = csv.Column("method"), condition = csv.Column("condition"), success = csv.Column("success");
  std::vector<Trial> trials;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    Trial t;
    t.method = csv.rows[i][method];
    t.condition = csv.rows[i][condition];
    if (t.method.empty()) throw std::runtime_error(csv.Where(i, method) + "empty method name");
    if (t.condition.empty()) throw std::runtime_error(csv.Where(i, condition) + "empty condition name");
    std::string s = csv.rows[i][success];
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (s == "1" || s == "true" || s == "yes" || s == "success") {
      t.success = true;
    } else if (s == "0" || s == "false" || s == "no" || s == "failure") {
      t.success = false;
    } else {
      throw std::runtime_error(csv.Where(i, success) + "'" + csv.rows[i][success] +
                               "' is not a success value (1/0, true/false, yes/no, success/failure)");
    }
    trials.push_back(t);
  }
  if (trials.empty()) throw std::runtime_error(path + ": no trials (expected rows of method,condition,success)");
  return trials;
}

std::string FormatConditionTableMarkdown(const ConditionTable& t, const std::string& reference) {
  const int ref = t.MethodIndex(reference);
  if (ref < 0) throw std::invalid_argument("reference method '" + reference + "' is not in the table");
  const bool has_friction = std::any_of(t.friction.begin(), t.friction.end(), [](double f) { return !std::isnan(f); });
  std::string out = "| condition |";
  std::string rule = "|---|";
  if (has_friction) {
    out += " friction |";
    rule += "---|";
  }
  for (const std::string& m : t.methods) {
    out += " " + m + " |";
    rule += "---|";
  }
  for (std::size_t m = 0; m < t.methods.size(); ++m) {
    if (static_cast<int>(m) == ref) continue;
    out += " p one-sided (" + t.methods[m] + " worse than " + reference + ") | p two-sided |";
    rule += "---|---|";
  }
  out += "\n" + rule + "\n";
  auto row = [&](const std::string& name, const std::string& friction, const std::vector<SuccessCount>& counts) {
    std::string line = "| " + name + " |";
    if (has_friction) line += " " + friction + " |";
    for (const SuccessCount& c : counts) line += " " + (c.trials ? Percent(c) : std::string("-")) + " |";
    for (std::size_t m = 0; m < counts.size(); ++m) {
      if (static_cast<int>(m) == ref) continue;
      const RowP p = Compare(counts[m], counts[ref]);
      if (!p.valid) {
        line += " - | - |";
      } else {
        line += " " + FormatProbability(p.fisher.p_less, p.fisher.log10_p_less) + " | " +
                FormatProbability(p.fisher.p_two_sided, p.fisher.log10_p_two_sided) + " |";
      }
    }
    return line + "\n";
  };
  for (std::size_t c = 0; c < t.conditions.size(); ++c) {
    std::vector<SuccessCount> counts;
    for (std::size_t m = 0; m < t.methods.size(); ++m) counts.push_back(t.counts[m][c]);
    char mu[32] = "";
    if (!std::isnan(t.friction[c])) std::snprintf(mu, sizeof(mu), "%g", t.friction[c]);
    out += row(t.conditions[c], mu, counts);
  }
  std::vector<SuccessCount> pooled;
  for (std::size_t m = 0; m < t.methods.size(); ++m) pooled.push_back(t.Pooled(m));
  out += row("**all**", "", pooled);
  return out;
}

std::string FormatConditionTableCsv(const ConditionTable& t, const std::string& reference) {
  const int ref = t.MethodIndex(reference);
  if (ref < 0) throw std::invalid_argument("reference method '" + reference + "' is not in the table");
  std::string out =
      "# p values: Fisher's exact test of the method against the reference; one-sided = method worse\n"
      "condition,friction,method,successes,trials,rate,reference,p_one_sided,log10_p_one_sided,p_two_sided,"
      "log10_p_two_sided\n";
  auto rows = [&](const std::string& name, double friction, auto count_of) {
    for (std::size_t m = 0; m < t.methods.size(); ++m) {
      const SuccessCount c = count_of(m);
      const RowP p = static_cast<int>(m) == ref ? RowP{} : Compare(c, count_of(ref));
      char buf[512];
      std::snprintf(buf, sizeof(buf), "%s,%.10g,%s,%lld,%lld,%.10g,%s,%.17g,%.17g,%.17g,%.17g\n", name.c_str(), friction,
                    t.methods[m].c_str(), static_cast<long long>(c.successes), static_cast<long long>(c.trials),
                    c.trials ? static_cast<double>(c.successes) / static_cast<double>(c.trials) : std::nan(""),
                    reference.c_str(), p.valid ? p.fisher.p_less : std::nan(""),
                    p.valid ? p.fisher.log10_p_less : std::nan(""), p.valid ? p.fisher.p_two_sided : std::nan(""),
                    p.valid ? p.fisher.log10_p_two_sided : std::nan(""));
      out += buf;
    }
  };
  for (std::size_t c = 0; c < t.conditions.size(); ++c) {
    rows(t.conditions[c], t.friction[c], [&](std::size_t m) { return t.counts[m][c]; });
  }
  rows("all", std::nan(""), [&](std::size_t m) { return t.Pooled(m); });
  return out;
}

}  // namespace rcap
