#pragma once
// Human-readable reports of rcap's statistics (the text printed by rcap-stats).

#include <string>
#include <vector>

#include "stats/binning.h"
#include "stats/fisher.h"

namespace rcap {

/// Formats a probability with 6 significant digits ("0.0523148", "2.82125e-04"). `log10_p` is
/// used when `p` is below the smallest normal double (or 0 after underflow), so e.g.
/// log10_p = -851.27 prints as "5.36e-852"-style text instead of 0.
std::string FormatProbability(double p, double log10_p);

/// The report of `rcap-stats fisher A B`: the 2x2 table, both success rates with Wilson intervals
/// at `confidence`, and Fisher's exact p values (two-sided, one-sided less = A worse than B,
/// one-sided greater = A better than B) with their log10. Throws std::invalid_argument for
/// invalid counts or confidence.
std::string FormatFisherReport(const SuccessCount& method_a, const SuccessCount& method_b,
                               double confidence = 0.95);

/// The report of `rcap-stats interval K/N`: the rate with its Wilson and Clopper-Pearson
/// intervals at `confidence`. Throws std::invalid_argument for invalid counts or confidence.
std::string FormatRateReport(const SuccessCount& count, double confidence = 0.95);

/// Output formats of rcap-stats fisher, interval and difference: the human text, or one record as
/// CSV (a header line and a value line) or JSON (one object), for scripts (reports/rcap_files.py).
enum class ReportFormat { kText, kCsv, kJson };
/// "text", "csv" or "json"; throws std::invalid_argument naming the value otherwise.
ReportFormat ParseReportFormat(const std::string& name);

/// One record of named fields, in order: numbers printed round-trip exact (%.17g), integers as
/// integers. CSV: header line, value line; JSON: one object on one line.
class Record {
 public:
  Record& Add(const std::string& name, double value);
  Record& Add(const std::string& name, long long value);
  Record& Add(const std::string& name, const std::string& value);
  std::string Format(ReportFormat format) const;  ///< kCsv or kJson

 private:
  struct Field {
    std::string name, value;
    bool quoted;
  };
  std::vector<Field> fields_;
};

/// `rcap-stats fisher` in `format`: text is FormatFisherReport; csv/json carry both counts, rates,
/// Wilson bounds at `confidence`, the three p values and their log10 (which keep their size where
/// p underflows to 0).
std::string FisherRecord(const SuccessCount& method_a, const SuccessCount& method_b, ReportFormat format,
                         double confidence = 0.95);

/// `rcap-stats interval` in `format`: text is FormatRateReport; csv/json carry the count, the rate
/// and the Wilson and Clopper-Pearson bounds.
std::string RateRecord(const SuccessCount& count, ReportFormat format, double confidence = 0.95);

/// The CSV header line of SuccessCurveCsvRows (with a units comment line before it).
std::string SuccessCurveCsvHeader(const std::string& parameter);

/// One CSV row per bin: label, bin edges, count, successes, rate, Wilson and bootstrap bands.
std::string SuccessCurveCsvRows(const std::string& label, const SuccessCurve& curve);

}  // namespace rcap
