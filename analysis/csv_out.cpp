#include "analysis/csv_out.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

namespace ava::analysis {

namespace {

// Fixed-format number; NaN (no value) is an empty field. Adding 0.0 turns a
// -0.0 into 0.0, so the text does not depend on how a zero was reached.
void num(std::string& s, const char* fmt, double v) {
  s += ',';
  if (std::isnan(v)) return;
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v + 0.0);
  s += buf;
}

void integer(std::string& s, long long v) {
  s += ',';
  s += std::to_string(v);
}

}  // namespace

std::string csv_quote(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + '"';
}

std::string aoi_metrics_csv(const std::vector<AoiMetrics>& rows) {
  std::vector<const AoiMetrics*> order;
  for (const auto& r : rows) order.push_back(&r);
  std::stable_sort(order.begin(), order.end(), [](const AoiMetrics* a, const AoiMetrics* b) {
    return std::tie(a->agent, a->aoi) < std::tie(b->agent, b->aoi);
  });
  std::string s = kAoiMetricsHeader;
  s += '\n';
  for (const AoiMetrics* m : order) {
    s += csv_quote(m->agent);
    s += ',';
    s += csv_quote(m->aoi);
    integer(s, m->number_of_glances);
    num(s, "%.1f", m->glance_duration_mean_ms);
    num(s, "%.1f", m->glance_duration_max_ms);
    num(s, "%.1f", m->total_glance_time_ms);
    num(s, "%.4f", m->glance_frequency_hz);
    num(s, "%.1f", m->time_to_first_glance_ms);
    num(s, "%.1f", m->dwell_time_total_ms);
    integer(s, m->number_of_fixations);
    num(s, "%.1f", m->total_duration_of_fixations_ms);
    num(s, "%.1f", m->average_duration_of_fixations_ms);
    num(s, "%.1f", m->time_to_first_fixation_ms);
    num(s, "%.1f", m->duration_of_first_fixation_ms);
    integer(s, m->number_of_visits);
    num(s, "%.1f", m->total_duration_of_visits_ms);
    integer(s, m->number_of_revisits);
    s += '\n';
  }
  return s;
}

std::string glances_csv(const std::vector<Glance>& rows) {
  std::vector<const Glance*> order;
  for (const auto& r : rows) order.push_back(&r);
  std::stable_sort(order.begin(), order.end(), [](const Glance* a, const Glance* b) {
    return std::tie(a->agent, a->aoi, a->number) < std::tie(b->agent, b->aoi, b->number);
  });
  std::string s = kGlancesHeader;
  s += '\n';
  for (const Glance* g : order) {
    s += csv_quote(g->agent);
    s += ',';
    s += csv_quote(g->aoi);
    integer(s, g->number);
    num(s, "%.4f", g->start_s);
    num(s, "%.4f", g->end_s);
    num(s, "%.1f", g->glance_ms());
    num(s, "%.4f", g->dwell_start_s);
    num(s, "%.1f", g->dwell_ms());
    integer(s, static_cast<long long>(g->fixations));
    s += '\n';
  }
  return s;
}

std::string transitions_csv(const std::vector<Transitions>& per_agent) {
  struct Row {
    const std::string *agent, *from, *to;
    int count;
    double p;
  };
  std::vector<Row> rows;
  for (const auto& t : per_agent)
    for (const auto& l : t.links)
      rows.push_back({&t.agent, &t.labels[static_cast<std::size_t>(l.from)], &t.labels[static_cast<std::size_t>(l.to)],
                      l.count, l.probability});
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    return std::tie(*a.agent, *a.from, *a.to) < std::tie(*b.agent, *b.from, *b.to);
  });
  std::string s = kTransitionsHeader;
  s += '\n';
  for (const Row& r : rows) {
    s += csv_quote(*r.agent);
    s += ',';
    s += csv_quote(*r.from);
    s += ',';
    s += csv_quote(*r.to);
    integer(s, r.count);
    num(s, "%.4f", r.p);
    s += '\n';
  }
  return s;
}

}  // namespace ava::analysis
