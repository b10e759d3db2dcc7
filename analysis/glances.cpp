#include "analysis/glances.hpp"

#include <algorithm>
#include <limits>
#include <cmath>
#include <stdexcept>

namespace ava::analysis {

namespace {

// The precondition of every per-agent function: one agent, in start order.
void check_agent_fixations(const std::vector<Fixation>& fx, const char* fn) {
  for (std::size_t i = 1; i < fx.size(); ++i) {
    if (fx[i].agent != fx[0].agent)
      throw std::invalid_argument(std::string(fn) + ": fixations of several agents (" + fx[0].agent + ", " +
                                  fx[i].agent + "); pass one agent's, e.g. from by_agent()");
    if (fx[i].start_s < fx[i - 1].start_s)
      throw std::invalid_argument(std::string(fn) + ": fixations not in start order; sort them with by_agent()");
  }
}

void check_run(double run_s, const char* fn) {
  if (!(run_s > 0)) throw std::invalid_argument(std::string(fn) + ": run duration must be > 0 s");
}

// Runs of consecutive fixations with the same label; label < 0 is "not on
// the AOI" and makes no glance (used by the single-AOI glances).
std::vector<Glance> runs(const std::vector<Fixation>& fx, const std::vector<int>& label,
                         const std::vector<std::string>& names) {
  std::vector<Glance> out;
  std::vector<int> numbers(names.size(), 0);
  for (std::size_t i = 0; i < fx.size();) {
    const int l = label[i];
    std::size_t j = i + 1;
    while (j < fx.size() && label[j] == l) ++j;
    if (l >= 0) {
      Glance g;
      g.agent = fx[i].agent;
      g.aoi = names[static_cast<std::size_t>(l)];
      g.number = ++numbers[static_cast<std::size_t>(l)];
      // ISO 15007: the glance starts when gaze leaves the previous fixation.
      g.start_s = i > 0 ? fx[i - 1].end_s : fx[i].start_s;
      g.dwell_start_s = fx[i].start_s;
      g.end_s = fx[j - 1].end_s;
      g.first_fixation = i;
      g.fixations = j - i;
      out.push_back(std::move(g));
    }
    i = j;
  }
  return out;
}

// Labels of glance_sequence(): index of the primary AOI, or aois.size() for kOtherAoi.
std::vector<int> primary_labels(const std::vector<Fixation>& fx, const std::vector<Aoi>& aois, bool& any_other) {
  std::vector<int> label(fx.size());
  any_other = false;
  for (std::size_t i = 0; i < fx.size(); ++i) {
    const int p = primary_aoi(fx[i], aois);
    if (p < 0) any_other = true;
    label[i] = p < 0 ? static_cast<int>(aois.size()) : p;
  }
  return label;
}

std::vector<std::string> sequence_names(const std::vector<Aoi>& aois) {
  std::vector<std::string> names;
  names.reserve(aois.size() + 1);
  for (const auto& a : aois) names.push_back(a.name);
  names.emplace_back(kOtherAoi);
  return names;
}

}  // namespace

std::vector<std::string> agents(const std::vector<Fixation>& fixations) {
  std::vector<std::string> out;
  for (const auto& f : fixations) out.push_back(f.agent);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::map<std::string, std::vector<Fixation>> by_agent(const std::vector<Fixation>& fixations) {
  std::map<std::string, std::vector<Fixation>> out;
  for (const auto& f : fixations) out[f.agent].push_back(f);
  for (auto& [name, fx] : out)
    std::stable_sort(fx.begin(), fx.end(), [](const Fixation& a, const Fixation& b) {
      return a.start_s != b.start_s ? a.start_s < b.start_s : a.start_frame < b.start_frame;
    });
  return out;
}

std::vector<Fixation> fixations_of(const std::vector<Fixation>& fixations, const std::string& agent) {
  std::vector<Fixation> mine;
  for (const auto& f : fixations)
    if (f.agent == agent) mine.push_back(f);
  auto m = by_agent(mine);
  return m.empty() ? std::vector<Fixation>{} : std::move(m.begin()->second);
}

std::vector<Glance> glances(const std::vector<Fixation>& agent_fixations, const Aoi& aoi) {
  check_agent_fixations(agent_fixations, "glances");
  std::vector<int> label(agent_fixations.size());
  for (std::size_t i = 0; i < agent_fixations.size(); ++i) label[i] = on_aoi(agent_fixations[i], aoi) ? 0 : -1;
  return runs(agent_fixations, label, {aoi.name});
}

std::vector<Glance> all_glances(const std::vector<Fixation>& fixations, const std::vector<Aoi>& aois) {
  std::vector<const Aoi*> sorted;
  for (const auto& a : aois) sorted.push_back(&a);
  std::stable_sort(sorted.begin(), sorted.end(), [](const Aoi* a, const Aoi* b) { return a->name < b->name; });
  std::vector<Glance> out;
  for (const auto& [agent, fx] : by_agent(fixations))
    for (const Aoi* a : sorted)
      for (auto& g : glances(fx, *a)) out.push_back(std::move(g));
  return out;
}

std::vector<Glance> glance_sequence(const std::vector<Fixation>& agent_fixations, const std::vector<Aoi>& aois) {
  check_agent_fixations(agent_fixations, "glance_sequence");
  bool any_other = false;
  const std::vector<int> label = primary_labels(agent_fixations, aois, any_other);
  return runs(agent_fixations, label, sequence_names(aois));
}

AoiMetrics aoi_metrics(const std::vector<Fixation>& agent_fixations, const Aoi& aoi, double run_s) {
  check_run(run_s, "aoi_metrics");
  AoiMetrics m;
  m.aoi = aoi.name;
  if (!agent_fixations.empty()) m.agent = agent_fixations.front().agent;
  const std::vector<Glance> gl = glances(agent_fixations, aoi);
  m.number_of_glances = static_cast<int>(gl.size());
  m.number_of_visits = m.number_of_glances;  // a visit is a glance without its transition in
  m.number_of_revisits = std::max(0, m.number_of_visits - 1);
  for (const auto& g : gl) {
    m.total_glance_time_ms += g.glance_ms();
    m.dwell_time_total_ms += g.dwell_ms();
    m.glance_duration_max_ms = std::isnan(m.glance_duration_max_ms) ? g.glance_ms()
                                                                     : std::max(m.glance_duration_max_ms, g.glance_ms());
  }
  m.total_duration_of_visits_ms = m.dwell_time_total_ms;
  m.glance_frequency_hz = m.number_of_glances / run_s;
  if (!gl.empty()) {
    m.glance_duration_mean_ms = m.total_glance_time_ms / m.number_of_glances;
    m.time_to_first_glance_ms = gl.front().start_s * 1000.0;
  }
  for (const auto& f : agent_fixations) {
    if (!on_aoi(f, aoi)) continue;
    const double d = (f.end_s - f.start_s) * 1000.0;
    if (m.number_of_fixations == 0) {
      m.time_to_first_fixation_ms = f.start_s * 1000.0;
      m.duration_of_first_fixation_ms = d;
    }
    ++m.number_of_fixations;
    m.total_duration_of_fixations_ms += d;
  }
  if (m.number_of_fixations > 0)
    m.average_duration_of_fixations_ms = m.total_duration_of_fixations_ms / m.number_of_fixations;
  return m;
}

std::vector<AoiMetrics> all_aoi_metrics(const std::vector<Fixation>& fixations, const std::vector<Aoi>& aois,
                                        double run_s) {
  std::vector<AoiMetrics> out;
  for (const auto& [agent, fx] : by_agent(fixations))
    for (const auto& a : aois) {
      AoiMetrics m = aoi_metrics(fx, a, run_s);
      m.agent = agent;
      out.push_back(std::move(m));
    }
  std::stable_sort(out.begin(), out.end(), [](const AoiMetrics& a, const AoiMetrics& b) {
    return a.agent != b.agent ? a.agent < b.agent : a.aoi < b.aoi;
  });
  return out;
}

const Transitions::Link* Transitions::find(const std::string& from, const std::string& to) const {
  const auto f = std::find(labels.begin(), labels.end(), from);
  const auto t = std::find(labels.begin(), labels.end(), to);
  if (f == labels.end() || t == labels.end()) return nullptr;
  const Link key{static_cast<int>(f - labels.begin()), static_cast<int>(t - labels.begin()), 0, 0};
  const auto it = std::lower_bound(links.begin(), links.end(), key, [](const Link& a, const Link& b) {
    return a.from != b.from ? a.from < b.from : a.to < b.to;
  });
  return it != links.end() && it->from == key.from && it->to == key.to ? &*it : nullptr;
}

int Transitions::count(const std::string& from, const std::string& to) const {
  const Link* l = find(from, to);
  return l ? l->count : 0;
}

double Transitions::prob(const std::string& from, const std::string& to) const {
  const Link* l = find(from, to);
  return l ? l->probability : 0.0;
}

Transitions transitions(const std::vector<Fixation>& agent_fixations, const std::vector<Aoi>& aois) {
  check_agent_fixations(agent_fixations, "transitions");
  bool any_other = false;
  const std::vector<int> label = primary_labels(agent_fixations, aois, any_other);
  Transitions t;
  if (!agent_fixations.empty()) t.agent = agent_fixations.front().agent;
  t.labels = sequence_names(aois);
  if (!any_other) t.labels.pop_back();
  // Glance level: a transition is a change of primary AOI between consecutive fixations.
  for (std::size_t i = 1; i < label.size(); ++i)
    if (label[i] != label[i - 1]) t.links.push_back({label[i - 1], label[i], 1, 0.0});
  std::sort(t.links.begin(), t.links.end(),
            [](const auto& a, const auto& b) { return a.from != b.from ? a.from < b.from : a.to < b.to; });
  // Merge equal links, then divide by each row's sum.
  std::vector<Transitions::Link> merged;
  for (const auto& l : t.links) {
    if (!merged.empty() && merged.back().from == l.from && merged.back().to == l.to) ++merged.back().count;
    else merged.push_back(l);
  }
  for (std::size_t b = 0; b < merged.size();) {
    std::size_t e = b;
    int sum = 0;
    while (e < merged.size() && merged[e].from == merged[b].from) sum += merged[e++].count;
    for (std::size_t k = b; k < e; ++k) merged[k].probability = static_cast<double>(merged[k].count) / sum;
    b = e;
  }
  t.links = std::move(merged);
  return t;
}

std::vector<Transitions> all_transitions(const std::vector<Fixation>& fixations, const std::vector<Aoi>& aois) {
  std::vector<Transitions> out;
  for (const auto& [agent, fx] : by_agent(fixations)) out.push_back(transitions(fx, aois));
  return out;
}

namespace {

/// The first t in (after, until] at which t - after reaches the threshold in force
/// at t (spans with a threshold only); +inf when there is none.
double first_due(const std::vector<ThresholdSpan>& spans, double after, double until) {
  for (const auto& sp : spans) {
    if (sp.threshold_s <= 0 || sp.to_s <= after) continue;
    const double t = std::max(sp.from_s, after + sp.threshold_s);
    if (t <= std::min(sp.to_s, until) + kTimeEpsilonS && t > after) return t;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

IntervalStats monitor_intervals(const std::vector<Fixation>& agent_fixations, const Aoi& site,
                                const std::vector<ThresholdSpan>& thresholds, double run_s) {
  check_run(run_s, "monitor_intervals");
  IntervalStats s;
  s.aoi = site.name;
  if (!agent_fixations.empty()) s.agent = agent_fixations.front().agent;
  s.thresholds = thresholds;
  double start = 0.0;  // the monitoring start
  for (const auto& sp : thresholds)
    if (sp.threshold_s > 0) {
      start = sp.from_s;
      break;
    }
  // Samples: glance starts, and again each threshold in force while a glance lasts.
  std::vector<double> samples;
  for (const auto& g : glances(agent_fixations, site)) {
    double t = g.dwell_start_s;
    samples.push_back(t);
    for (;;) {
      t = first_due(thresholds, t, g.end_s);
      if (!std::isfinite(t) || t >= g.end_s) break;
      samples.push_back(t);
    }
  }
  double last = start;
  for (double t : samples) {
    if (t + kTimeEpsilonS < start) continue;  // before monitoring began
    const double v = std::max(0.0, t - last);
    s.intervals_s.push_back(v);
    // Over when the threshold in force fell due strictly inside the interval.
    const double due = first_due(thresholds, last, t);
    if (std::isfinite(due) && due + kTimeEpsilonS < t) ++s.over_threshold;
    last = t;
  }
  s.unseen_at_end_s = std::max(0.0, run_s - last);
  s.count = static_cast<int>(s.intervals_s.size());
  if (s.count > 0) {
    double sum = 0, mx = 0;
    for (double v : s.intervals_s) {
      sum += v;
      mx = std::max(mx, v);
    }
    s.mean_s = sum / s.count;
    s.max_s = mx;
    s.share_over_threshold = static_cast<double>(s.over_threshold) / s.count;
  }
  return s;
}

IntervalStats monitor_intervals(const std::vector<Fixation>& agent_fixations, const Aoi& site, double threshold_s,
                                double run_s) {
  IntervalStats s = monitor_intervals(agent_fixations, site, {{0.0, run_s, threshold_s}}, run_s);
  s.threshold_s = threshold_s;
  return s;
}

TimeShares time_shares(const std::vector<Fixation>& agent_fixations, double run_s) {
  check_run(run_s, "time_shares");
  check_agent_fixations(agent_fixations, "time_shares");
  TimeShares t;
  if (!agent_fixations.empty()) t.agent = agent_fixations.front().agent;
  t.run_s = run_s;
  for (const char* l : {"intentional", "exogenous", "spontaneous"}) t.level[l] = 0.0;
  double total = 0;       // sum of clipped fixation durations (the share base)
  double covered_to = 0;  // union of fixation intervals: they come in start order
  for (const auto& f : agent_fixations) {
    const double a = std::clamp(f.start_s, 0.0, run_s), b = std::clamp(f.end_s, 0.0, run_s);
    const double d = b - a;
    total += d;
    t.level[f.level] += d;
    t.source[f.source] += d;
    const double from = std::max(a, covered_to);
    if (b > from) t.fixation_s += b - from;
    covered_to = std::max(covered_to, b);
  }
  for (auto* m : {&t.level, &t.source})
    for (auto& [k, v] : *m) v = total > 0 ? v / total : 0.0;
  t.saccade_share = (run_s - t.fixation_s) / run_s;
  return t;
}

DrivingCriteria driving_criteria(const std::vector<Fixation>& agent_fixations, const std::vector<Aoi>& aois,
                                 const Aoi& road, double t0_s, double t1_s) {
  if (!(t1_s > t0_s)) throw std::invalid_argument("driving_criteria: the window must have t1 > t0");
  DrivingCriteria d;
  if (!agent_fixations.empty()) d.agent = agent_fixations.front().agent;
  d.road = road.name;
  d.t0_s = t0_s;
  d.t1_s = t1_s;
  for (const auto& g : glance_sequence(agent_fixations, aois)) {
    if (on_aoi(agent_fixations[g.first_fixation], road)) continue;
    const double a = std::max(g.start_s, t0_s), b = std::min(g.end_s, t1_s);
    if (b <= a) continue;  // outside the task
    const double dur = b - a;
    ++d.off_road_glances;
    d.total_eyes_off_road_s += dur;
    d.longest_off_road_glance_s = std::max(d.longest_off_road_glance_s, dur);
    if (dur > kNhtsaLongGlanceS + kTimeEpsilonS) ++d.long_off_road_glances;
  }
  if (d.off_road_glances > 0) {
    d.mean_off_road_glance_s = d.total_eyes_off_road_s / d.off_road_glances;
    d.share_long_off_road_glances = static_cast<double>(d.long_off_road_glances) / d.off_road_glances;
    d.mean_pass = d.mean_off_road_glance_s <= kNhtsaMaxMeanOffRoadGlanceS + kTimeEpsilonS;
  }
  // 15 % rounded up, in integers so that 15 % of 20 is exactly 3.
  d.long_glances_allowed = (kNhtsaMaxLongGlancePercent * d.off_road_glances + 99) / 100;
  d.long_glance_pass = d.long_off_road_glances <= d.long_glances_allowed;
  d.total_pass = d.total_eyes_off_road_s <= kNhtsaMaxTotalEyesOffRoadS + kTimeEpsilonS;
  return d;
}

}  // namespace ava::analysis
