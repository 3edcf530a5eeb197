// rcap-stats: statistics for comparing planners (Fisher's exact test, binomial intervals).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "planner/io/conditions.h"
#include "planner/io/outcome_file.h"
#include "planner/base/cli.h"
#include "planner/base/atomic_file.h"
#include "planner/base/model_params.h"
#include "stats/bootstrap.h"
#include "stats/condition_table.h"
#include "stats/fisher.h"
#include "stats/gate.h"
#include "stats/report.h"

namespace {

// Positional outcomes files as (name, path) pairs for rcap::cli::CheckOutputPath.
std::vector<std::pair<std::string, std::string>> Inputs(const std::vector<std::string>& paths) {
  std::vector<std::pair<std::string, std::string>> named;
  for (const std::string& p : paths) named.emplace_back("input", p);
  return named;
}


constexpr const char* kUsage =
    "Usage:\n"
    "  rcap-stats fisher [--format text|csv|json] A B\n"
    "                            Fisher's exact test of A against B, e.g. rcap-stats fisher 23/30 29/30\n"
    "                            (A and B are SUCCESSES/TRIALS; 'less' = A worse, 'greater' = A better)\n"
    "  rcap-stats interval [--format text|csv|json] K/N\n"
    "                            Wilson and Clopper-Pearson 95% intervals of a success rate\n"
    "  rcap-stats curve --param P [--bins 200] [--bootstrap 1000] [--seed 1] --out CURVE.csv OUTCOMES.h5...\n"
    "                            binned success curves over P (friction, stiffness, damping) on the\n"
    "                            scenario's evaluation interval, one labelled curve per outcomes file\n"
    "  rcap-stats heatmap --x P --y Q [--bins 50] --out GRID.csv OUTCOMES.h5...\n"
    "                            2-D success grid over two parameters (e.g. --x stiffness --y damping)\n"
    "  rcap-stats table [--reference M] [--out TABLE.md] [--csv TABLE.csv] OUTCOMES.h5... | --trials LOG.csv\n"
    "                            success per named condition and method with Fisher tests (Table I), from\n"
    "                            outcomes files evaluated with --conditions or from a trial log\n"
    "                            (CSV columns method,condition,success)\n"
    "  rcap-stats gate --baseline B.h5|B.csv... --current C.h5... [--alpha 0.05] [--write-counts NEW.csv]\n"
    "                            regression gate: exit 4 if any (scenario, method) success rate dropped\n"
    "                            significantly (one-sided Fisher) or is missing from the current run\n"
    "  rcap-stats difference [--bootstrap 2000] [--seed 1] [--paired] [--format text|csv|json] A.h5 B.h5\n"
    "                            pooled success rate of A minus B (outcomes files) with a 95 % interval\n"
    "                            from a bootstrap that resamples whole plans\n"
    "  rcap-stats --help         this help\n";

int Usage(const std::string& problem) {
  std::fprintf(stderr, "rcap-stats: %s\n%s", problem.c_str(), kUsage);
  return rcap::cli::kExitUsage;
}

void CheckParam(const std::string& option, const std::string& param) {
  if (param != "friction" && param != "stiffness" && param != "damping") {
    throw boost::program_options::error(option + " must be friction, stiffness or damping, not '" + param + "'");
  }
}

// The evaluation interval of a parameter in the scenario an outcomes file was made for.
double ValueOf(const rcap::ExecutionOutcome& o, const std::string& param) {
  return param == "friction" ? o.params.friction
         : param == "stiffness" ? o.params.stiffness_Nm_per_rad
                                : o.params.damping_Nms_per_rad;
}

std::string LabelOf(const rcap::OutcomeTable& t) { return t.header.method + "_N" + std::to_string(t.header.particles); }

// rcap-stats curve: one success curve per outcomes file, on the scenario's evaluation interval.
int Curve(int argc, char** argv) {
  namespace po = boost::program_options;
  std::string param, out;
  int bins = 0, bootstrap = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> inputs;
  po::options_description desc("Usage: rcap-stats curve [options] OUTCOMES.h5...\nOptions");
  desc.add_options()("help,h", "show this help")("param", po::value(&param)->required(),
                                                "friction | stiffness | damping")(
      "bins", po::value(&bins)->default_value(200), "bins on the log2 axis")(
      "bootstrap", po::value(&bootstrap)->default_value(1000), "bootstrap resamples of whole plans (0: none)")(
      "seed", po::value(&seed)->default_value(1), "seed of the bootstrap stream")(
      "out", po::value(&out)->required(), "CSV file to write")("outcomes", po::value(&inputs)->required(), "");
  po::variables_map vm;
  if (!rcap::cli::ParseCommandLine(argc, argv, desc, &vm, "outcomes")) return rcap::cli::kExitOk;
  CheckParam("--param", param);
  if (bins < 1 || bins > 100000) throw po::error("--bins must be in [1, 100000]");
  if (bootstrap < 0 || bootstrap > 1000000) throw po::error("--bootstrap must be in [0, 1e6]");
  rcap::cli::CheckOutputPath("--out", out, Inputs(inputs));
  std::string csv = rcap::SuccessCurveCsvHeader(param);
  for (const std::string& path : inputs) {
    const rcap::OutcomeTable t = rcap::ReadOutcomeFile(path);
    const rcap::EvalInterval& range = t.header.Interval(param, path);
    std::vector<double> x;
    std::vector<bool> success;
    std::vector<std::int64_t> cluster;
    for (const rcap::ExecutionOutcome& o : t.rows) {
      x.push_back(ValueOf(o, param));
      success.push_back(o.success);
      cluster.push_back(o.plan);
    }
    rcap::SuccessCurveConfig config;
    config.lo = range.min;
    config.hi = range.max;
    config.num_bins = bins;
    config.bootstrap_resamples = bootstrap;
    const rcap::SuccessCurve curve = rcap::ComputeSuccessCurve(x, success, cluster, config, rcap::CounterRng(seed, 0));
    csv += rcap::SuccessCurveCsvRows(LabelOf(t), curve);
  }
  rcap::WriteFileAtomically(out, csv);
  std::cout << "wrote " << out << " (" << inputs.size() << " curves x " << bins << " bins)\n";
  return rcap::cli::kExitOk;
}

// rcap-stats heatmap: a 2-D success grid per outcomes file (the paper's Fig. 7).
int Heatmap(int argc, char** argv) {
  namespace po = boost::program_options;
  std::string px, py, out;
  int bins = 0, ybins = 0;
  std::vector<std::string> inputs;
  po::options_description desc("Usage: rcap-stats heatmap --x P --y Q [options] --out GRID.csv OUTCOMES.h5...\nOptions");
  desc.add_options()("help,h", "show this help")("x", po::value(&px)->required(), "friction | stiffness | damping")(
      "y", po::value(&py)->required(), "friction | stiffness | damping")(
      "bins", po::value(&bins)->default_value(50), "bins per axis (log2)")(
      "y-bins", po::value(&ybins)->default_value(0), "bins on the y axis (0: --bins)")(
      "out", po::value(&out)->required(), "CSV file to write")("outcomes", po::value(&inputs)->required(), "");
  po::variables_map vm;
  if (!rcap::cli::ParseCommandLine(argc, argv, desc, &vm, "outcomes")) return rcap::cli::kExitOk;
  CheckParam("--x", px);
  CheckParam("--y", py);
  if (px == py) throw po::error("--x and --y must differ");
  if (bins < 1 || bins > 10000 || ybins < 0 || ybins > 10000) {
    throw po::error("--bins must be in [1, 10000] and --y-bins in [0, 10000]");
  }
  rcap::cli::CheckOutputPath("--out", out, Inputs(inputs));
  std::string csv = "# success per cell of a log2 grid; x = " + px + ", y = " + py +
                    " (friction dimensionless, stiffness N m/rad, damping N m s/rad); rate empty where count = 0\n"
                    "label,x_left,x_right,y_left,y_right,count,successes,rate,x_param,y_param\n";
  for (const std::string& path : inputs) {
    const rcap::OutcomeTable t = rcap::ReadOutcomeFile(path);
    const rcap::EvalInterval& rx = t.header.Interval(px, path);
    const rcap::EvalInterval& ry = t.header.Interval(py, path);
    std::vector<double> x, y;
    std::vector<bool> success;
    for (const rcap::ExecutionOutcome& o : t.rows) {
      x.push_back(ValueOf(o, px));
      y.push_back(ValueOf(o, py));
      success.push_back(o.success);
    }
    rcap::SuccessGridConfig config;
    config.x_lo = rx.min;
    config.x_hi = rx.max;
    config.num_x_bins = bins;
    config.y_lo = ry.min;
    config.y_hi = ry.max;
    config.num_y_bins = ybins > 0 ? ybins : bins;
    const rcap::SuccessGrid g = rcap::ComputeSuccessGrid(x, y, success, config);
    for (int iy = 0; iy < g.num_y_bins; ++iy) {
      for (int ix = 0; ix < g.num_x_bins; ++ix) {
        const std::size_t k = g.index(ix, iy);
        char line[512];
        std::snprintf(line, sizeof(line), "%s,%.17g,%.17g,%.17g,%.17g,%lld,%lld,", LabelOf(t).c_str(), g.x_edges[ix],
                      g.x_edges[ix + 1], g.y_edges[iy], g.y_edges[iy + 1], static_cast<long long>(g.count[k]),
                      static_cast<long long>(g.successes[k]));
        csv += line;
        if (g.count[k] > 0) {
          std::snprintf(line, sizeof(line), "%.17g", g.rate[k]);
          csv += line;
        }
        csv += "," + px + "," + py + "\n";
      }
    }
  }
  rcap::WriteFileAtomically(out, csv);
  std::cout << "wrote " << out << " (" << inputs.size() << " grids)\n";
  return rcap::cli::kExitOk;
}

// Trials of outcomes files evaluated under named conditions; `table` gets their frictions.
std::vector<rcap::Trial> ConditionTrials(const std::vector<std::string>& paths, rcap::ConditionTable* names) {
  std::vector<rcap::Trial> trials;
  std::vector<rcap::Condition> first;
  for (const std::string& path : paths) {
    const rcap::OutcomeTable t = rcap::ReadOutcomeFile(path);
    if (t.header.conditions.empty()) {
      throw std::runtime_error(path + ": not evaluated under named conditions (rcap-evaluate --conditions FILE)");
    }
    if (std::find(names->methods.begin(), names->methods.end(), LabelOf(t)) == names->methods.end()) {
      names->methods.push_back(LabelOf(t));  // also a method without trials (no solved plans)
    }
    const std::vector<rcap::Condition> conditions =
        rcap::ParseConditions(t.header.conditions, path + " (attribute 'conditions')");
    if (first.empty()) {
      first = conditions;
    } else {
      for (const rcap::Condition& c : conditions) {
        for (const rcap::Condition& f : first) {
          if (f.name == c.name && f.friction != c.friction) {
            throw std::runtime_error(path + ": condition '" + c.name + "' has friction " + std::to_string(c.friction) +
                                     ", " + paths.front() + " has " + std::to_string(f.friction));
          }
        }
      }
    }
    for (const rcap::Condition& c : conditions) {
      if (std::find(names->conditions.begin(), names->conditions.end(), c.name) == names->conditions.end()) {
        names->conditions.push_back(c.name);
        names->friction.push_back(c.friction);
      }
    }
    for (const rcap::ExecutionOutcome& o : t.rows) {
      if (o.condition < 0 || o.condition >= static_cast<std::int64_t>(conditions.size())) {
        throw std::runtime_error(path + ": execution of draw " + std::to_string(o.draw) + " has condition index " +
                                 std::to_string(o.condition) + " outside the file's conditions");
      }
      trials.push_back(rcap::Trial{LabelOf(t), conditions[o.condition].name, o.success});
    }
  }
  return trials;
}

int Table(int argc, char** argv) {
  namespace po = boost::program_options;
  std::string trials_path, reference, out, csv_out;
  std::vector<std::string> inputs;
  po::options_description desc(
      "Usage: rcap-stats table [options] OUTCOMES.h5...   or   rcap-stats table --trials LOG.csv [options]\nOptions");
  desc.add_options()("help,h", "show this help")(
      "trials", po::value(&trials_path), "trial log CSV with columns method,condition,success (e.g. real-robot runs)")(
      "reference", po::value(&reference),
      "method every other is tested against (default: the last method, e.g. mbest_N10)")(
      "out", po::value(&out), "Markdown file to write (default: print it)")(
      "csv", po::value(&csv_out), "also write the numbers as CSV")("outcomes", po::value(&inputs), "");
  po::variables_map vm;
  if (!rcap::cli::ParseCommandLine(argc, argv, desc, &vm, "outcomes")) return rcap::cli::kExitOk;
  if (trials_path.empty() == inputs.empty()) throw po::error("give either --trials LOG.csv or outcomes files");
  std::vector<std::pair<std::string, std::string>> table_inputs = Inputs(inputs);
  table_inputs.emplace_back("--trials", trials_path);
  if (vm.count("out")) rcap::cli::CheckOutputPath("--out", out, table_inputs);
  if (vm.count("csv")) rcap::cli::CheckOutputPath("--csv", csv_out, table_inputs);
  rcap::ConditionTable order;
  const std::vector<rcap::Trial> trials = trials_path.empty() ? ConditionTrials(inputs, &order) : rcap::ReadTrialLog(trials_path);
  if (trials.empty()) throw std::runtime_error("no executions in the outcomes files (no solved plans?)");
  rcap::ConditionTable table = rcap::TabulateTrials(trials, order.conditions, order.methods);
  for (std::size_t c = 0; c < order.friction.size(); ++c) table.friction[c] = order.friction[c];
  if (reference.empty()) {
    // The last method that has trials (a method without solved plans cannot be the reference).
    for (std::size_t m = table.methods.size(); m-- > 0;) {
      if (table.Pooled(m).trials > 0) {
        reference = table.methods[m];
        break;
      }
    }
  }
  if (table.MethodIndex(reference) < 0) throw po::error("--reference '" + reference + "' is not one of the table's methods");
  const std::string md = "Success per condition; p: Fisher's exact test against " + reference +
                         " (one-sided: the method is worse; two-sided: they differ).\n\n" +
                         rcap::FormatConditionTableMarkdown(table, reference);
  if (!csv_out.empty()) rcap::WriteFileAtomically(csv_out, rcap::FormatConditionTableCsv(table, reference));
  if (out.empty()) {
    std::cout << md;
  } else {
    rcap::WriteFileAtomically(out, md);
    std::cout << "wrote " << out << " (" << table.conditions.size() << " conditions x " << table.methods.size()
              << " methods)\n";
  }
  return rcap::cli::kExitOk;
}

// Pooled success counts per "scenario/method_NX" of outcomes files (or counts CSV files).
std::vector<rcap::GateCount> GateCounts(const std::vector<std::string>& paths) {
  std::vector<rcap::GateCount> counts;
  for (const std::string& path : paths) {
    if (path.size() > 4 && path.substr(path.size() - 4) == ".csv") {
      for (const rcap::GateCount& c : rcap::ReadGateCounts(path)) counts.push_back(c);
      continue;
    }
    const rcap::OutcomeTable t = rcap::ReadOutcomeFile(path);
    rcap::GateCount c;
    c.key = t.header.provenance.scenario + "/" + LabelOf(t);
    for (const rcap::ExecutionOutcome& o : t.rows) c.count.successes += o.success;
    c.count.trials = static_cast<std::int64_t>(t.rows.size());
    counts.push_back(c);
  }
  return counts;
}

constexpr int kExitRegression = 4;

int Gate(int argc, char** argv) {
  namespace po = boost::program_options;
  std::vector<std::string> baseline, current;
  std::string write_counts;
  double alpha = 0;
  po::options_description desc("Usage: rcap-stats gate --baseline B.h5|B.csv... --current C.h5... [--alpha A] [--write-counts NEW.csv]\nOptions");
  desc.add_options()("help,h", "show this help")(
      "baseline", po::value(&baseline)->multitoken()->required(),
      "outcomes files (.h5) or counts files (.csv, see --write-counts) of the accepted run")(
      "current", po::value(&current)->multitoken()->required(), "outcomes files of the run under test")(
      "write-counts", po::value(&write_counts),
      "write the current run's pooled counts as CSV (key,successes,trials): the next baseline")(
      "alpha", po::value(&alpha)->default_value(0.05), "significance level of the one-sided Fisher test");
  po::variables_map vm;
  if (!rcap::cli::ParseCommandLine(argc, argv, desc, &vm)) return rcap::cli::kExitOk;
  rcap::cli::RequireInRange("--alpha", alpha, 1e-300, 0.5);
  if (vm.count("write-counts")) {
    std::vector<std::pair<std::string, std::string>> gate_inputs = Inputs(current);
    for (const std::string& b : baseline) gate_inputs.emplace_back("--baseline", b);
    rcap::cli::CheckOutputPath("--write-counts", write_counts, gate_inputs);
  }
  const std::vector<rcap::GateCount> base = GateCounts(baseline), now = GateCounts(current);
  std::int64_t base_trials = 0;
  for (const rcap::GateCount& c : base) base_trials += c.count.trials;
  if (base_trials == 0) {
    std::string names;
    for (const std::string& b : baseline) names += (names.empty() ? "" : ", ") + b;
    throw std::runtime_error("gate: baseline " + names + " holds no executions (a header only?): nothing to check against");
  }
  const rcap::GateResult result = rcap::RegressionGate(base, now, alpha);
  if (!write_counts.empty()) rcap::WriteFileAtomically(write_counts, rcap::FormatGateCounts(now));
  std::cout << rcap::FormatGate(result, alpha);
  return result.regressed() ? kExitRegression : rcap::cli::kExitOk;
}

// --paired: B's rows are A's draws (same plan, draw, condition and parameters, row by row, equal
// value for value), so plan j of both was replayed on the same executions; else the first row that
// differs is named, with both values.
void RequireSameDraws(const std::string& a_path, const rcap::OutcomeTable& a, const std::string& b_path,
                      const rcap::OutcomeTable& b) {
  const std::string both = a_path + " and " + b_path;
  const std::string hint = ": pairs need the same plans replayed on the same draws (rcap-evaluate with the same --seed, "
                           "--executions and --vary)";
  const std::size_t n = std::min(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < n; ++i) {
    const rcap::ExecutionOutcome &x = a.rows[i], &y = b.rows[i];
    auto fail = [&](const char* field, const std::string& u, const std::string& v, const std::string& more = "") {
      throw std::runtime_error("difference --paired: " + both + " differ in '" + field + "' at execution row " +
                               std::to_string(i) + " (" + u + " against " + v + ")" + hint + more);
    };
    auto number = [](double v) { return rcap::cli::Format("%.17g", v); };
    if (x.plan != y.plan) {
      fail("plan", std::to_string(x.plan), std::to_string(y.plan),
           "; a trajectory solved in one run only? rcap-evaluate --include-unsolved replays every trajectory");
    }
    if (x.draw != y.draw) fail("draw", std::to_string(x.draw), std::to_string(y.draw));
    if (x.condition != y.condition) fail("condition", std::to_string(x.condition), std::to_string(y.condition));
    for (const rcap::ModelParamField& f : rcap::kModelParamFields) {
      if (x.params.*f.member != y.params.*f.member) fail(f.name, number(x.params.*f.member), number(y.params.*f.member));
    }
  }
  if (a.rows.size() != b.rows.size()) {
    throw std::runtime_error("difference --paired: " + both + " hold " + std::to_string(a.rows.size()) + " and " +
                             std::to_string(b.rows.size()) + " executions, the first " + std::to_string(n) +
                             " of them alike" + hint);
  }
}

// rcap-stats difference: the pooled rate difference of two outcomes files, plan-bootstrap interval
// (--paired: plan j of A against plan j of B, on the same draws).
int Difference(int argc, char** argv) {
  namespace po = boost::program_options;
  int bootstrap = 0;
  std::uint64_t seed = 0;
  std::string format;
  bool paired = false;
  std::vector<std::string> inputs;
  po::options_description desc("Usage: rcap-stats difference [options] A.h5 B.h5\nOptions");
  desc.add_options()("help,h", "show this help")("bootstrap", po::value(&bootstrap)->default_value(2000),
                                                "resamples of whole plans")(
      "seed", po::value(&seed)->default_value(1), "seed of the bootstrap stream")(
      "paired", po::bool_switch(&paired),
      "plan j of A and plan j of B are the same trajectory (planned from the same streams, e.g. two settings "
      "of one planner) replayed on the same draws (the draws are checked): resample plan indices, both "
      "methods together")(
      "format", po::value(&format)->default_value("text"), "text | csv | json")("outcomes", po::value(&inputs)->required(), "");
  po::variables_map vm;
  if (!rcap::cli::ParseCommandLine(argc, argv, desc, &vm, "outcomes")) return rcap::cli::kExitOk;
  if (inputs.size() != 2) throw po::error("difference takes two outcomes files, got " + std::to_string(inputs.size()));
  if (bootstrap < 1 || bootstrap > 10000000) throw po::error("--bootstrap must be in [1, 1e7]");
  if (format != "text" && format != "csv" && format != "json") throw po::error("--format must be text, csv or json");
  std::vector<std::vector<rcap::PlanCount>> sets;
  std::vector<std::string> labels;
  std::vector<rcap::OutcomeTable> tables;  // kept for --paired's check only
  for (const std::string& path : inputs) {
    rcap::OutcomeTable t = rcap::ReadOutcomeFile(path);
    std::map<std::int64_t, rcap::PlanCount> per_plan;
    for (const rcap::ExecutionOutcome& o : t.rows) {
      per_plan[o.plan].successes += o.success;
      per_plan[o.plan].trials += 1;
    }
    if (per_plan.empty()) throw std::runtime_error(path + ": no executions");
    std::vector<rcap::PlanCount> plans;
    for (const auto& [plan, count] : per_plan) plans.push_back(count);
    sets.push_back(plans);
    labels.push_back(LabelOf(t));
    if (paired) tables.push_back(std::move(t));
  }
  if (paired) RequireSameDraws(inputs[0], tables[0], inputs[1], tables[1]);
  const rcap::CounterRng rng(seed, 0x64696666);
  const rcap::RateDifference d = paired ? rcap::BootstrapPairedRateDifference(sets[0], sets[1], bootstrap, rng)
                                        : rcap::BootstrapRateDifference(sets[0], sets[1], bootstrap, rng);
  if (format != "text") {
    rcap::Record rec;
    rec.Add("a", labels[0])
        .Add("b", labels[1])
        .Add("plans_a", static_cast<long long>(sets[0].size()))
        .Add("plans_b", static_cast<long long>(sets[1].size()))
        .Add("difference", d.difference)
        .Add("lower", d.lower)
        .Add("upper", d.upper)
        .Add("resamples", static_cast<long long>(d.resamples))
        .Add("paired", static_cast<long long>(paired));
    std::cout << rec.Format(rcap::ParseReportFormat(format));
  } else {
    std::printf("%s - %s: %+.2f percentage points, 95 %% %splan-bootstrap interval [%+.2f, %+.2f] (%zu vs %zu plans, "
                "%d resamples)\n",
                labels[0].c_str(), labels[1].c_str(), 100 * d.difference, paired ? "paired " : "", 100 * d.lower,
                100 * d.upper, sets[0].size(), sets[1].size(), d.resamples);
  }
  return rcap::cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return rcap::cli::Run("rcap-stats", argc, argv, [&] {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty()) return Usage("missing subcommand");
    if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
      std::cout << kUsage;
      return rcap::cli::kExitOk;
    }
    const std::string& command = args[0];
    if (command == "curve") return Curve(argc - 1, argv + 1);
    if (command == "difference") return Difference(argc - 1, argv + 1);
    if (command == "gate") return Gate(argc - 1, argv + 1);
    if (command == "heatmap") return Heatmap(argc - 1, argv + 1);
    if (command == "table") return Table(argc - 1, argv + 1);
    const std::size_t want = command == "fisher" ? 2 : command == "interval" ? 1 : 0;
    if (want == 0) return Usage("unknown subcommand '" + command + "'");
    // Positional counts, and --format text|csv|json (or --format=...) anywhere among them.
    std::vector<std::string> positional;
    rcap::ReportFormat format = rcap::ReportFormat::kText;
    try {
      for (std::size_t i = 1; i < args.size(); ++i) {
        if (args[i] == "--format") {
          if (i + 1 == args.size()) return Usage("--format needs a value: text, csv or json");
          format = rcap::ParseReportFormat(args[++i]);
        } else if (args[i].rfind("--format=", 0) == 0) {
          format = rcap::ParseReportFormat(args[i].substr(9));
        } else {
          positional.push_back(args[i]);
        }
      }
    } catch (const std::invalid_argument& e) {
      return Usage(e.what());
    }
    if (positional.size() != want) {
      return Usage(command + " takes " + std::to_string(want) + " argument(s), got " +
                   std::to_string(positional.size()));
    }
    std::vector<rcap::SuccessCount> counts;
    try {
      for (const std::string& a : positional) counts.push_back(rcap::ParseSuccessCount(a));
    } catch (const std::invalid_argument& e) {
      return Usage(e.what());
    }
    std::cout << (command == "fisher" ? rcap::FisherRecord(counts[0], counts[1], format)
                                      : rcap::RateRecord(counts[0], format));
    return rcap::cli::kExitOk;
  });
}
