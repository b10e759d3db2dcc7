#include "sim/output.hpp"

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "io/output.hpp"
#include "sim/headeye.hpp"

#ifndef AVA_VERSION
#define AVA_VERSION "0.0.0"
#endif

namespace ava {
namespace fs = std::filesystem;

namespace {

void appendf(std::string& s, const char* fmt, double v) {
  char buf[64];
  // Negative zero prints as "-0.000"; fold it so equal states print equally.
  if (v == 0.0) v = 0.0;
  const int n = std::snprintf(buf, sizeof buf, fmt, v);
  if (n < 0) throw std::runtime_error(std::string("cannot format a number with ") + fmt);
  if (static_cast<std::size_t>(n) < sizeof buf) {
    s.append(buf, static_cast<std::size_t>(n));
    return;
  }
  // "%.4f" of 1e300 is 305 characters: print again into a buffer that fits.
  std::string big(static_cast<std::size_t>(n) + 1, '\0');
  std::snprintf(big.data(), big.size(), fmt, v);
  s.append(big.data(), static_cast<std::size_t>(n));
}

void appendi(std::string& s, long long v) {
  char buf[24];  // 20 digits and a sign fit
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, end);
}

std::FILE* open_or_throw(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw io::WriteError(path, std::strerror(errno));
  return f;
}

void write_or_throw(std::FILE* f, const std::string& s, const std::string& what) {
  if (!s.empty() && std::fwrite(s.data(), 1, s.size(), f) != s.size()) throw io::WriteError(what, std::strerror(errno));
}

/// ",head_pan,head_tilt,eye_pan,eye_tilt": the eyes as their mean (vergence leaves them apart).
void append_angles(std::string& s, const HeadEyeState& he) {
  const double eye_pan = 0.5 * (he.eye[0].pan_deg + he.eye[1].pan_deg);
  const double eye_tilt = 0.5 * (he.eye[0].tilt_deg + he.eye[1].tilt_deg);
  for (double v : {he.head.pan_deg, he.head.tilt_deg, eye_pan, eye_tilt}) {
    s += ',';
    appendf(s, "%.3f", v);
  }
}

void json_string(std::string& out, const std::string& s) {
  out += '"';
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  out += '"';
}

}  // namespace

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + '"';
}

std::string entry_name(const Scenario& sc, const GazeEntry& e) {
  switch (e.kind) {
    case TargetKind::Site: return sc.sites[e.index].name;
    case TargetKind::Figure: return sc.figures[e.index].name;
    case TargetKind::Point:
      switch (e.source) {
        case Source::LocomotionNet:
          if (e.travels_with_agent()) return "ground";
          break;
        case Source::SearchNet: {
          return "search(" + (e.index >= 0 ? sc.figures[e.index].name : std::string("none")) + ")";
        }
        case Source::None:  // the initial line of sight: empty space
          return "none";
        case Source::MonitorNet:
        case Source::LimitNet:
        case Source::ReachNet:
        case Source::MotionSensor:
        case Source::SpontaneousNet:
          break;
      }
      return e.index >= 0 ? sc.figures[e.index].name : std::string("none");
  }
  return "none";
}

std::string landed_name(const Scenario& sc, int figure, const Vec3& point) {
  if (figure >= 0) return sc.figures[figure].name;
  return point.z() < 0.05 ? "ground" : "none";
}

std::string target_name(const Scenario& sc, const GazeEntry& e, int landed, const Vec3& point) {
  return e.kind == TargetKind::Point ? landed_name(sc, landed, point) : entry_name(sc, e);
}

RunWriter::RunWriter(const Scenario& sc, const std::string& dir) : sc_(sc), dir_(dir) {
  for (const char* name : {"fixations.csv", "frames.csv", "run.json"}) {
    final_.push_back((fs::path(dir) / name).string());
    tmp_.push_back((fs::path(dir) / io::temp_name("." + std::string(name))).string());
    guards_.push_back(std::make_unique<io::TempGuard>(tmp_.back()));
  }
  fix_ = open_or_throw(tmp_[0]);
  frames_ = open_or_throw(tmp_[1]);
  write_or_throw(fix_, std::string(kFixationsHeader) + "\n", tmp_[0]);
  write_or_throw(frames_, std::string(kFramesHeader) + "\n", tmp_[1]);
  line_.reserve(1 << 16);
}

RunWriter::~RunWriter() {
  if (fix_) std::fclose(fix_);
  if (frames_) std::fclose(frames_);
  if (!committed_) {
    std::error_code ec;
    for (const auto& t : tmp_) fs::remove(t, ec);
  }
}

void RunWriter::fixation_rows() {
  std::stable_sort(fixations_.begin(), fixations_.end(), [](const FixationRecord& a, const FixationRecord& b) {
    return a.agent != b.agent ? a.agent < b.agent : a.start_frame < b.start_frame;
  });
  for (const FixationRecord& r : fixations_) {
    std::string& s = line_;
    s.clear();
    s += csv_field(sc_.agents[r.agent].name);
    s += ',';
    appendi(s, r.start_frame);
    s += ',';
    appendi(s, r.end_frame);
    s += ',';
    // Event times in whole ms (the model rounds them so); the duration is their difference.
    const long long start_ms = std::llround(r.start_s * 1000.0), end_ms = std::llround(r.end_s * 1000.0);
    appendf(s, "%.3f", static_cast<double>(start_ms) / 1000.0);
    s += ',';
    appendf(s, "%.3f", static_cast<double>(end_ms) / 1000.0);
    s += ',';
    appendf(s, "%.1f", static_cast<double>(end_ms - start_ms));
    s += ',';
    s += csv_field(target_name(sc_, r.entry, r.landed, r.point));
    s += ',';
    s += to_string(r.entry.kind);
    s += ',';
    s += to_string(r.entry.level);
    s += ',';
    s += to_string(r.entry.source);
    for (int k = 0; k < 3; ++k) {
      s += ',';
      appendf(s, "%.4f", r.point[k]);
    }
    append_angles(s, r.he);
    s += '\n';
    write_or_throw(fix_, s, tmp_[0]);
  }
}

void RunWriter::on_frame(const FrameLog& log) {
  fixations_.insert(fixations_.end(), log.fixations.begin(), log.fixations.end());
  nothing_new_.resize(sc_.agents.size(), 0);
  for (std::size_t i = 0; i < log.agents.size(); ++i) nothing_new_[i] += log.agents[i].nothing_new;
  std::string& s = line_;
  s.clear();
  for (std::size_t i = 0; i < log.agents.size(); ++i) {
    const AgentFrame& f = log.agents[i];
    appendi(s, log.frame);
    s += ',';
    appendf(s, "%.4f", log.time_s);
    s += ',';
    s += csv_field(sc_.agents[i].name);
    for (int k = 0; k < 3; ++k) {
      s += ',';
      appendf(s, "%.4f", f.feet[k]);
    }
    s += ',';
    if (f.has_target) {
      s += csv_field(target_name(sc_, f.target, f.landed, f.target.point));
      s += ',';
      s += to_string(f.target.level);
    } else {
      s += ',';
    }
    auto list = [&](int begin, int count) {
      std::string l;
      for (int k = 0; k < count; ++k) {
        if (k) l += ';';
        l += entry_name(sc_, log.entries[begin + k]);
      }
      s += csv_field(l);
    };
    s += ',';
    list(f.list_begin, f.intention_count);
    s += ',';
    list(f.list_begin + f.intention_count, f.plist_count);
    s += ',';
    s += f.spontaneous ? "yes" : "no";
    append_angles(s, f.he);
    // The line of sight: the upper body's heading, the cyclopean eye and the unit gaze (README).
    s += ',';
    appendf(s, "%.3f", f.body_heading_deg);
    for (int k = 0; k < 3; ++k) {
      s += ',';
      appendf(s, "%.4f", f.eye[k]);
    }
    for (int k = 0; k < 3; ++k) {
      s += ',';
      appendf(s, "%.6f", f.gaze[k]);
    }
    s += '\n';
  }
  write_or_throw(frames_, s, tmp_[1]);
}

std::string run_json(const Scenario& sc, const SimState& st, const std::string& fov_name,
                     const std::vector<long long>& nothing_new) {
  std::string j = "{\n  \"program\": \"ava\",\n  \"version\": \"" AVA_VERSION "\",\n  \"scenario\": {\"path\": ";
  json_string(j, sc.path);
  j += ", \"sha256\": \"" + sc.sha256 + "\"},\n  \"seed\": ";
  j += std::to_string(st.seed);  // unsigned: seeds go up to 2^64-1
  j += ",\n  \"settings\": {\"frame_rate_hz\": ";
  appendf(j, "%.6g", sc.settings.frame_rate_hz);
  j += ", \"duration_s\": ";
  appendf(j, "%.6g", sc.settings.duration_s);
  j += ", \"end\": ";
  if (sc.settings.end) json_string(j, sc.settings.end->text());
  else j += "null";
  j += ", \"max_duration_s\": ";
  appendf(j, "%.6g", sc.settings.max_duration_s);
  j += ", \"conspicuity_space\": ";
  j += sc.settings.conspicuity_space == ColorSpace::Luv ? "\"luv\"" : "\"rgb\"";
  j += ", \"field_of_view\": ";
  json_string(j, fov_name);
  j += "},\n  \"frames\": ";
  appendi(j, st.frame);
  j += ",\n  \"duration_s\": ";
  appendf(j, "%.4f", st.time_s);
  j += ",\n  \"agents\": [";
  for (std::size_t i = 0; i < sc.agents.size(); ++i) {
    if (i) j += ", ";
    json_string(j, sc.agents[i].name);
  }
  j += "],\n  \"frames_with_nothing_new_in_view\": {";
  for (std::size_t i = 0; i < sc.agents.size(); ++i) {
    if (i) j += ", ";
    json_string(j, sc.agents[i].name);
    j += ": ";
    appendi(j, i < nothing_new.size() ? nothing_new[i] : 0);
  }
  j += "},\n  \"requests\": [";
  for (std::size_t i = 0; i < sc.requests.size(); ++i) {
    const Request& r = sc.requests[i];
    if (i) j += ", ";
    j += "{\"agent\": ";
    json_string(j, sc.agents[r.agent].name);
    j += ", \"action\": ";
    json_string(j, to_string(r.action));
    j += ", \"status\": ";
    json_string(j, to_string(st.requests[i]));
    j += "}";
  }
  j += "],\n  \"files\": [\"fixations.csv\", \"frames.csv\", \"run.json\"]\n}\n";
  return j;
}

void RunWriter::commit(const SimState& st, const std::string& fov_name) {
  stage(st, fov_name);
  io::CommitGuard commit;  // a signal waits until all three are in place
  rename_staged();
}

void RunWriter::stage(const SimState& st, const std::string& fov_name) {
  fixation_rows();
  std::FILE* js = open_or_throw(tmp_[2]);
  const std::string j = run_json(sc_, st, fov_name, nothing_new_);
  const bool ok = std::fwrite(j.data(), 1, j.size(), js) == j.size();
  const int write_errno = errno;
  const bool closed = std::fclose(js) == 0;
  if (!ok || !closed) throw io::WriteError(tmp_[2], std::strerror(ok ? errno : write_errno));
  for (std::size_t i = 0; i < 2; ++i) {
    std::FILE*& f = i == 0 ? fix_ : frames_;
    // fflush first: a full disk is reported on the buffered tail too.
    const bool flushed = std::fflush(f) == 0 && !std::ferror(f);
    const int e = errno;
    const bool closed_ok = std::fclose(f) == 0;
    f = nullptr;
    if (!flushed || !closed_ok) throw io::WriteError(tmp_[i], std::strerror(flushed ? errno : e));
  }
}

void RunWriter::rename_staged() {
  for (std::size_t i = 0; i < tmp_.size(); ++i) fs::rename(tmp_[i], final_[i]);
  committed_ = true;
}

}  // namespace ava
