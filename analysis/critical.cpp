#include "analysis/critical.hpp"

#include "analysis/aoi.hpp"

#include <algorithm>
#include <cstdio>

namespace ava::analysis {

std::vector<CriticalOutcome> critical_outcomes(const std::vector<Fixation>& fixations,
                                               const std::vector<EventOnset>& onsets) {
  std::vector<CriticalOutcome> out;
  for (const EventOnset& e : onsets) {
    CriticalOutcome o;
    o.name = e.name;
    o.agent = e.agent;
    o.onset_s = e.onset_s;
    o.deadline_s = e.deadline_s;
    const double until = e.onset_s + e.deadline_s;
    const Aoi wanted_aoi{e.name, e.look_at};  // membership as every AOI: a member or one of its sites
    auto wanted = [&](const Fixation& f) { return on_aoi(f, wanted_aoi); };
    for (const Fixation& f : fixations) {
      if (f.agent != e.agent || f.end_s <= e.onset_s || f.start_s > until) continue;
      if (wanted(f)) {
        o.attended = true;
        o.latency_ms = std::max(0.0, f.start_s - e.onset_s) * 1000.0;
        break;
      }
      if (o.looked_at_instead.empty() || o.looked_at_instead.back() != f.target) o.looked_at_instead.push_back(f.target);
    }
    if (o.attended) o.looked_at_instead.clear();
    out.push_back(std::move(o));
  }
  return out;
}

std::string critical_events_csv(const std::vector<CriticalOutcome>& outcomes, const std::vector<Collision>& collisions) {
  std::string s = "event,agent,onset_s,deadline_s,attended,latency_ms,looked_at_instead\n";
  char buf[64];
  for (const CriticalOutcome& o : outcomes) {
    s += o.name + "," + o.agent + ",";
    std::snprintf(buf, sizeof buf, "%.4f,%.4f,", o.onset_s, o.deadline_s);
    s += buf;
    s += o.attended ? "attended," : "unattended,";
    if (o.latency_ms) {
      std::snprintf(buf, sizeof buf, "%.1f", *o.latency_ms);
      s += buf;
    }
    s += ",";
    for (std::size_t i = 0; i < o.looked_at_instead.size(); ++i) s += (i ? ";" : "") + o.looked_at_instead[i];
    s += "\n";
  }
  for (const Collision& c : collisions) {
    std::snprintf(buf, sizeof buf, "%.4f", c.time_s);
    s += "collision," + c.agent + "," + buf + ",,failure,," + c.figure + "\n";
  }
  return s;
}

}  // namespace ava::analysis
