#include "bench/figure.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace gymrpc::bench {
namespace {

double Ratio(double value, double baseline) { return baseline == 0.0 ? 0.0 : value / baseline; }

std::string JsonString(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      absl::StrAppend(&out, "\\", std::string(1, c));
    } else if (static_cast<unsigned char>(c) < 0x20) {
      absl::StrAppend(&out,
                      absl::StrFormat("\\u%04x", static_cast<int>(static_cast<unsigned char>(c))));
    } else {
      out.push_back(c);
    }
  }
  return out + "\"";
}

// Seven significant digits: nanoseconds for times up to 10 ms, KiB up to 10 GB, and the small
// ratios of memory figures (KiB per environment against a whole server). JSON has no NaN or
// infinity, and none can arise here (ratios guard against a zero baseline).
std::string JsonNumber(double value) { return absl::StrFormat("%.7g", value); }

std::string JsonBool(bool value) { return value ? "true" : "false"; }

}  // namespace

Percentiles SingleValue(double value) { return {.p50 = value, .p99 = value}; }

double RatioP50(const Figure& figure) { return Ratio(figure.value.p50, figure.baseline_value.p50); }

double RatioP99(const Figure& figure) { return Ratio(figure.value.p99, figure.baseline_value.p99); }

std::string FigureToJson(const Figure& figure) {
  return absl::StrCat(
      "{\"name\": ", JsonString(figure.name), ", \"unit\": ", JsonString(figure.unit),
      ", \"p50\": ", JsonNumber(figure.value.p50), ", \"p99\": ", JsonNumber(figure.value.p99),
      ", \"baseline_p50\": ", JsonNumber(figure.baseline_value.p50),
      ", \"baseline_p99\": ", JsonNumber(figure.baseline_value.p99),
      ", \"ratio_p50\": ", JsonNumber(RatioP50(figure)),
      ", \"ratio_p99\": ", JsonNumber(RatioP99(figure)), ", \"samples\": ", figure.samples,
      ", \"baseline\": ", JsonString(figure.baseline), ", \"target_ratio_p50\": ",
      figure.target_ratio_p50 ? JsonNumber(*figure.target_ratio_p50) : "null",
      ", \"target_note\": ", figure.target_note.empty() ? "null" : JsonString(figure.target_note),
      ", \"higher_is_better\": ", JsonBool(figure.higher_is_better),
      ", \"single_value\": ", JsonBool(figure.single_value), "}");
}

}  // namespace gymrpc::bench
