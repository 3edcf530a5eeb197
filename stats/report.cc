#include "stats/report.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

#include "planner/base/intervals.h"

namespace rcap {
namespace {

std::string Format(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

// log10 p with 6 decimals; values that round to zero print as "0.000000", never "-0.000000".
std::string FormatLog10(double log10_p) {
  return Format("%.6f", std::fabs(log10_p) < 5e-7 ? 0.0 : log10_p);
}

std::string FormatInterval(const RateInterval& r) {
  return "[" + Format("%.6f", r.lower) + ", " + Format("%.6f", r.upper) + "]";
}

std::string Pad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : std::string(width - s.size(), ' ') + s;
}

std::string Percent(double confidence) { return Format("%g", 100.0 * confidence) + "%"; }

}  // namespace

std::string FormatProbability(double p, double log10_p) {
  if (p >= DBL_MIN || !std::isfinite(log10_p)) return Format("%.6g", p);
  // Below the normal range: mantissa and exponent from log10 p.
  double exponent = std::floor(log10_p);
  double mantissa = std::pow(10.0, log10_p - exponent);
  if (mantissa >= 9.999995) {  // would print as "10.0000e..."
    mantissa /= 10.0;
    exponent += 1.0;
  }
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.5fe%+04.0f", mantissa, exponent);
  // Match %g's style: drop trailing zeros of the mantissa.
  std::string s(buf);
  const std::size_t e = s.find('e');
  std::string m = s.substr(0, e);
  while (m.back() == '0') m.pop_back();
  if (m.back() == '.') m.pop_back();
  return m + s.substr(e);
}

std::string FormatFisherReport(const SuccessCount& method_a, const SuccessCount& method_b,
                               double confidence) {
  const FisherExactResult r = FisherExactTest(method_a, method_b);
  const std::string level = Percent(confidence);
  std::ostringstream out;
  out << "Fisher's exact test, A = " << method_a.successes << "/" << method_a.trials
      << " (first argument), B = " << method_b.successes << "/" << method_b.trials
      << " (second argument)\n\n";
  // Columns as wide as the largest count (plus two spaces), so counts of 10^9 and more stay apart.
  std::size_t width = 8;
  for (const SuccessCount* s : {&method_a, &method_b}) width = std::max(width, std::to_string(s->trials).size());
  width += 2;
  out << "   " << Pad("successes", width + 1) << Pad("failures", width) << Pad("trials", width)
      << "      rate  Wilson " << level << " interval\n";
  const auto row = [&](const char* name, const SuccessCount& s) {
    const RateInterval w = WilsonInterval(s.successes, s.trials, confidence);
    out << "  " << name << Pad(std::to_string(s.successes), width + 2)
        << Pad(std::to_string(s.failures()), width) << Pad(std::to_string(s.trials), width)
        << Pad(Format("%.6f", static_cast<double>(s.successes) / static_cast<double>(s.trials)),
               10)
        << "  " << FormatInterval(w) << "\n";
  };
  row("A", method_a);
  row("B", method_b);
  out << "\n";
  const auto p_line = [&](const char* label, double p, double log10_p) {
    std::string l(label);
    l.resize(42, ' ');
    out << "  " << l << "p = " << FormatProbability(p, log10_p) << "  (log10 p = "
        << FormatLog10(log10_p) << ")\n";
  };
  p_line("two-sided (A != B):", r.p_two_sided, r.log10_p_two_sided);
  p_line("one-sided less (A worse than B):", r.p_less, r.log10_p_less);
  p_line("one-sided greater (A better than B):", r.p_greater, r.log10_p_greater);
  out << "\nOne-sided p values test one direction only: 'less' is small when A's success rate is\n"
         "below B's, 'greater' when it is above. Say which one a table reports.\n";
  return out.str();
}

std::string FormatRateReport(const SuccessCount& count, double confidence) {
  const RateInterval w = WilsonInterval(count.successes, count.trials, confidence);
  const RateInterval cp = ClopperPearsonInterval(count.successes, count.trials, confidence);
  const std::string level = Percent(confidence);
  std::ostringstream out;
  out << "success rate " << count.successes << "/" << count.trials << " = "
      << Format("%.6f", static_cast<double>(count.successes) / static_cast<double>(count.trials))
      << "\n";
  out << "  Wilson " << level << " interval:          " << FormatInterval(w) << "\n";
  out << "  Clopper-Pearson " << level << " interval: " << FormatInterval(cp) << "\n";
  return out.str();
}

ReportFormat ParseReportFormat(const std::string& name) {
  if (name == "text") return ReportFormat::kText;
  if (name == "csv") return ReportFormat::kCsv;
  if (name == "json") return ReportFormat::kJson;
  throw std::invalid_argument("--format must be text, csv or json, not '" + name + "'");
}

Record& Record::Add(const std::string& name, double value) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", value);
  fields_.push_back({name, buf, false});
  return *this;
}

Record& Record::Add(const std::string& name, long long value) {
  fields_.push_back({name, std::to_string(value), false});
  return *this;
}

Record& Record::Add(const std::string& name, const std::string& value) {
  fields_.push_back({name, value, true});
  return *this;
}

std::string Record::Format(ReportFormat format) const {
  std::string out;
  if (format == ReportFormat::kCsv) {
    for (std::size_t i = 0; i < fields_.size(); ++i) out += (i ? "," : "") + fields_[i].name;
    out += "\n";
    for (std::size_t i = 0; i < fields_.size(); ++i) {
      const Field& f = fields_[i];
      const bool quote = f.quoted && f.value.find_first_of(",\"\n") != std::string::npos;
      std::string v = f.value;
      if (quote) {
        std::string q = "\"";
        for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
        v = q + "\"";
      }
      out += (i ? "," : "") + v;
    }
    return out + "\n";
  }
  if (format != ReportFormat::kJson) throw std::invalid_argument("Record::Format: csv or json");
  out = "{";
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    const Field& f = fields_[i];
    out += (i ? ", \"" : "\"") + f.name + "\": ";
    if (!f.quoted) {
      out += f.value;
      continue;
    }
    out += '"';
    for (char c : f.value) {
      if (c == '"' || c == '\\') out += '\\';
      if (static_cast<unsigned char>(c) < 0x20) {
        char esc[8];
        std::snprintf(esc, sizeof(esc), "\\u%04x", c);
        out += esc;
        continue;
      }
      out += c;
    }
    out += '"';
  }
  return out + "}\n";
}

std::string FisherRecord(const SuccessCount& method_a, const SuccessCount& method_b, ReportFormat format,
                         double confidence) {
  if (format == ReportFormat::kText) return FormatFisherReport(method_a, method_b, confidence);
  const FisherExactResult r = FisherExactTest(method_a, method_b);
  Record rec;
  rec.Add("confidence", confidence);
  const auto counts = [&](const char* name, const SuccessCount& s) {
    const RateInterval w = WilsonInterval(s.successes, s.trials, confidence);
    const std::string p(name);
    rec.Add(p + "_successes", static_cast<long long>(s.successes))
        .Add(p + "_trials", static_cast<long long>(s.trials))
        .Add(p + "_rate", static_cast<double>(s.successes) / static_cast<double>(s.trials))
        .Add(p + "_wilson_lower", w.lower)
        .Add(p + "_wilson_upper", w.upper);
  };
  counts("a", method_a);
  counts("b", method_b);
  rec.Add("p_two_sided", r.p_two_sided)
      .Add("p_less", r.p_less)
      .Add("p_greater", r.p_greater)
      .Add("log10_p_two_sided", r.log10_p_two_sided)
      .Add("log10_p_less", r.log10_p_less)
      .Add("log10_p_greater", r.log10_p_greater);
  return rec.Format(format);
}

std::string RateRecord(const SuccessCount& count, ReportFormat format, double confidence) {
  if (format == ReportFormat::kText) return FormatRateReport(count, confidence);
  const RateInterval w = WilsonInterval(count.successes, count.trials, confidence);
  const RateInterval cp = ClopperPearsonInterval(count.successes, count.trials, confidence);
  Record rec;
  rec.Add("successes", static_cast<long long>(count.successes))
      .Add("trials", static_cast<long long>(count.trials))
      .Add("rate", static_cast<double>(count.successes) / static_cast<double>(count.trials))
      .Add("confidence", confidence)
      .Add("wilson_lower", w.lower)
      .Add("wilson_upper", w.upper)
      .Add("clopper_pearson_lower", cp.lower)
      .Add("clopper_pearson_upper", cp.upper);
  return rec.Format(format);
}

std::string SuccessCurveCsvHeader(const std::string& parameter) {
  return "# binned success rate over " + parameter +
         " (log2-spaced bins); bands: Wilson 95 % per bin, bootstrap 95 % resampling whole plans\n"
         "label,bin,left,right,count,successes,rate,wilson_lower,wilson_upper,bootstrap_lower,bootstrap_upper\n";
}

std::string SuccessCurveCsvRows(const std::string& label, const SuccessCurve& curve) {
  std::ostringstream out;
  char line[512];
  for (std::size_t i = 0; i < curve.bins.size(); ++i) {
    const SuccessBin& b = curve.bins[i];
    std::snprintf(line, sizeof(line), "%s,%zu,%.9g,%.9g,%lld,%lld,%.6g,%.6g,%.6g,%.6g,%.6g\n", label.c_str(), i,
                  b.left_edge, b.right_edge, static_cast<long long>(b.count), static_cast<long long>(b.successes),
                  b.rate, b.wilson_lower, b.wilson_upper, b.bootstrap_lower, b.bootstrap_upper);
    out << line;
  }
  return out.str();
}

}  // namespace rcap
