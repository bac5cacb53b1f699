#include "midhmi/online/guided_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "midhmi/core/error.hpp"
#include "midhmi/models/default_model.hpp"

namespace midhmi::online {

namespace {

using json = nlohmann::json;

const json& field(const json& j, const char* key, const std::string& source) {
  const auto it = j.find(key);
  if (it == j.end()) throw InputError(source + ": protocol field '" + key + "' is missing");
  return *it;
}

double seconds(const json& j, const char* key, double fallback, double lo, double hi, const std::string& source) {
  const auto it = j.find(key);
  if (it == j.end()) return fallback;
  if (!it->is_number()) throw InputError(source + ": protocol field '" + key + "' must be a number of seconds");
  const double v = it->get<double>();
  if (!(v >= lo && v <= hi))
    throw InputError(source + ": protocol field '" + key + "' = " + it->dump() + " is outside " + std::to_string(lo).substr(0, 4) + ".." +
                     std::to_string(hi).substr(0, 5) + " s");
  return v;
}

}  // namespace

GuidedProtocol GuidedProtocol::parse(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(source + ": not a JSON protocol (byte " + std::to_string(e.byte) + ")");
  } catch (const json::out_of_range&) {  // a number beyond double's range: 1e999
    throw InputError(source + ": a number out of range");
  }
  if (!j.is_object()) throw InputError(source + ": a protocol is a JSON object");
  GuidedProtocol p;
  const json& name = field(j, "name", source);
  if (!name.is_string() || name.get<std::string>().empty()) throw InputError(source + ": protocol field 'name' must be a non-empty string");
  p.name = name.get<std::string>();
  if (auto it = j.find("description"); it != j.end()) {
    if (!it->is_string()) throw InputError(source + ": protocol field 'description' must be a string");
    p.description = it->get<std::string>();
  }
  if (auto it = j.find("rest"); it != j.end()) {
    if (!it->is_string() || it->get<std::string>().empty()) throw InputError(source + ": protocol field 'rest' must be a class name");
    p.rest = it->get<std::string>();
  }
  const json& g = field(j, "gestures", source);
  if (!g.is_array() || g.empty()) throw InputError(source + ": protocol field 'gestures' must be a non-empty array of class names");
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (!g[i].is_string() || g[i].get<std::string>().empty())
      throw InputError(source + ": protocol field 'gestures'[" + std::to_string(i) + "] must be a class name");
    const std::string n = g[i].get<std::string>();
    if (n == p.rest) throw InputError(source + ": protocol field 'gestures'[" + std::to_string(i) + "] is the rest class '" + n + "'");
    if (std::find(p.gestures.begin(), p.gestures.end(), n) != p.gestures.end())
      throw InputError(source + ": protocol field 'gestures'[" + std::to_string(i) + "] repeats '" + n + "' (use 'repetitions')");
    p.gestures.push_back(n);
  }
  if (auto it = j.find("repetitions"); it != j.end()) {
    if (!it->is_number_integer() || it->get<long>() < 1 || it->get<long>() > 1000)
      throw InputError(source + ": protocol field 'repetitions' must be an integer 1..1000");
    p.repetitions = it->get<int>();
  }
  p.hold_s = seconds(j, "hold_s", p.hold_s, 0.1, 600, source);
  p.rest_s = seconds(j, "rest_s", p.rest_s, 0.1, 600, source);
  p.lead_in_s = seconds(j, "lead_in_s", p.lead_in_s, 0.0, 600, source);
  return p;
}

GuidedProtocol GuidedProtocol::load(const std::filesystem::path& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path.string() + ": cannot read the protocol file");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse(ss.str(), path.string());
}

GuidedProtocol GuidedProtocol::find(const std::string& name_or_path) {
  std::error_code ec;
  if (std::filesystem::exists(name_or_path, ec) || name_or_path.find('/') != std::string::npos || name_or_path.ends_with(".json"))
    return load(name_or_path);
  return load(models::shipped_file("protocols", name_or_path + ".json", "protocol '" + name_or_path + "' (no such file, nor a shipped protocol)"));
}

std::vector<std::string> GuidedProtocol::classes() const {
  std::vector<std::string> c = {rest};
  c.insert(c.end(), gestures.begin(), gestures.end());
  return c;
}

double GuidedProtocol::duration_s() const noexcept { return lead_in_s + holds() * (hold_s + rest_s); }

std::string GuidedProtocol::to_json() const {
  nlohmann::ordered_json j = {{"name", name},           {"description", description}, {"rest", rest},
                              {"gestures", gestures},   {"repetitions", repetitions}, {"hold_s", hold_s},
                              {"rest_s", rest_s},       {"lead_in_s", lead_in_s}};
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::vector<Cue> cue_sequence(const GuidedProtocol& p) {
  using S = ConsoleCue::State;
  std::vector<Cue> cues;
  if (p.lead_in_s > 0) cues.push_back({S::lead_in, 0, p.lead_in_s, 0});
  int hold = 0;
  for (int r = 0; r < p.repetitions; ++r)
    for (std::size_t g = 0; g < p.gestures.size(); ++g) {
      ++hold;
      cues.push_back({S::hold, int(g) + 1, p.hold_s, hold});
      cues.push_back({S::rest, 0, p.rest_s, hold});
    }
  return cues;
}

CueSchedule::CueSchedule(GuidedProtocol protocol, double pause_after_s)
    : protocol_(std::move(protocol)), classes_(protocol_.classes()), cues_(cue_sequence(protocol_)), pause_after_s_(pause_after_s) {}

bool CueSchedule::update(double now, double data_until) {
  if (done()) return false;
  const bool streams_ok = now - data_until <= pause_after_s_;
  if (paused_) {
    if (!streams_ok) return false;
    // Start, or start the abandoned cue over.
    paused_ = false;
    if (started_ && !gaps_.empty()) gaps_.back().t_end = now;
    started_ = true;
    cue_start_ = now;
    return true;
  }
  bool changed = false;
  // Several cues may end within one step (a slow step): each keeps its own
  // exact interval, and only the data's coverage completes one.
  while (!done() && std::min(now, data_until) - cue_start_ >= cues_[next_].duration_s) {
    const double end = cue_start_ + cues_[next_].duration_s;
    const CueLabel l{cue_start_, end, cues_[next_].label};
    new_labels_.push_back(l);
    all_labels_.push_back(l);
    cue_start_ = end;
    ++next_;
    changed = true;
  }
  if (!done() && !streams_ok) {
    paused_ = true;
    gaps_.push_back({std::max(data_until, cue_start_), now, classes_[std::size_t(cues_[next_].label)]});
    return true;
  }
  return changed;
}

ConsoleCue CueSchedule::cue(double now, const std::string& why_paused) const {
  ConsoleCue c;
  c.total = protocol_.holds();
  if (done()) {
    c.state = ConsoleCue::State::done;
    c.index = c.total;
    c.gesture = protocol_.rest;
    c.message = "protocol complete";
    return c;
  }
  const Cue& k = cues_[next_];
  c.gesture = classes_[std::size_t(k.label)];
  c.index = k.hold;
  c.duration_s = k.duration_s;
  for (std::size_t i = next_ + 1; i < cues_.size(); ++i)
    if (cues_[i].kind == ConsoleCue::State::hold) {
      c.next = classes_[std::size_t(cues_[i].label)];
      break;
    }
  if (paused_) {
    c.state = ConsoleCue::State::paused;
    c.remaining_s = k.duration_s;
    c.message = (started_ ? "paused: " : "waiting for the devices: ") + (why_paused.empty() ? std::string("a stream is silent") : why_paused);
    return c;
  }
  c.state = k.kind;
  c.remaining_s = std::max(0.0, k.duration_s - (now - cue_start_));
  if (k.kind == ConsoleCue::State::hold) c.message = "make " + c.gesture + " and hold it";
  else c.message = c.next.empty() ? "rest" : "rest; next: " + c.next;
  return c;
}

std::vector<CueLabel> CueSchedule::take_labels() {
  std::vector<CueLabel> out;
  out.swap(new_labels_);
  return out;
}

}  // namespace midhmi::online
