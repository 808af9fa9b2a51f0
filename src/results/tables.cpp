// Trial records, CSV (RFC 4180) and Markdown tables.
#include <fmt/format.h>

#include <cmath>

#include "results/results.hpp"

namespace symgrasp::results {
namespace {

std::string cell_text(const Json* v) {
  if (!v || v->is_null()) return "";
  if (v->is_bool()) return v->as_bool() ? "true" : "false";
  // Nine significant digits: float32 mesh coordinates print without noise digits.
  if (v->is_number()) return std::isfinite(v->as_number()) ? fmt::format("{:.9g}", v->as_number()) : "";
  if (v->is_string()) return v->as_string();
  return v->dump(0);
}

std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

void TrialRecord::set(const std::string& column, Json value) {
  for (auto& [k, v] : values)
    if (k == column) { v = std::move(value); return; }
  values.emplace_back(column, std::move(value));
}

const Json* TrialRecord::get(const std::string& column) const {
  for (const auto& [k, v] : values)
    if (k == column) return &v;
  return nullptr;
}

double TrialRecord::number(const std::string& column) const {
  const Json* v = get(column);
  return v && v->is_number() ? v->as_number() : std::numeric_limits<double>::quiet_NaN();
}

std::string TrialRecord::text(const std::string& column) const {
  const Json* v = get(column);
  return v && v->is_string() ? v->as_string() : std::string();
}

std::string to_csv(const std::vector<TrialRecord>& records, const std::vector<std::string>& columns) {
  std::string out;
  for (const auto& c : columns) out += csv_escape(c) + ",";
  out += "status,reason\n";
  for (const auto& r : records) {
    for (const auto& c : columns) out += csv_escape(cell_text(r.get(c))) + ",";
    out += csv_escape(r.status) + "," + csv_escape(r.reason) + "\n";
  }
  return out;
}

std::string markdown_table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  auto esc = [](const std::string& s) {
    std::string o;
    for (char c : s) o += c == '|' ? std::string("\\|") : c == '\n' ? std::string(" ") : std::string(1, c);
    return o;
  };
  std::string out = "|";
  for (const auto& h : header) out += " " + esc(h) + " |";
  out += "\n|";
  for (std::size_t i = 0; i < header.size(); ++i) out += i == 0 ? " :--- |" : " ---: |";
  out += "\n";
  for (const auto& row : rows) {
    out += "|";
    for (std::size_t i = 0; i < header.size(); ++i) out += " " + esc(i < row.size() ? row[i] : "") + " |";
    out += "\n";
  }
  return out;
}

std::string format_number(double value, int digits) {
  if (!std::isfinite(value)) return "–";
  return fmt::format("{:.{}f}", value, digits);
}

}  // namespace symgrasp::results
