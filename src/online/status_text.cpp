#include "midhmi/online/status_text.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "midhmi/core/number_format.hpp"
#include "midhmi/online/link_auth.hpp"

namespace midhmi::online {

std::string milliseconds(double s) { return std::isfinite(s) ? format_number(std::round(s * 1e5) / 100) : std::string("-"); }

std::string status_line(const SessionStatus& s) {
  std::string line;
  for (const auto& st : s.streams) {
    if (!line.empty()) line += ' ';
    line += role_name(st.role);
    line += ' ' + std::to_string(std::lround(double(st.samples_in_period) / s.period_s)) + "/s";
  }
  line += " | lost";
  for (const auto& st : s.streams) line += ' ' + std::to_string(st.counters.lost);
  line += " bad";
  for (const auto& st : s.streams) line += ' ' + std::to_string(st.counters.frames_bad);
  line += " rejected";
  for (const auto& st : s.streams) line += ' ' + std::to_string(st.counters.auth.rejected());
  line += " | windows " + std::to_string(std::lround(double(s.windows_in_period) / s.period_s)) + "/s, invalid " +
          std::to_string(s.invalid_windows_in_period);
  line += " | latency p50 " + milliseconds(s.period_latency_p50_s) + " ms, p99 " + milliseconds(s.period_latency_p99_s) + " ms";
  return line;
}

std::string summary_line(const SessionStatus& s, const std::vector<std::pair<std::string, std::string>>& extra) {
  const DecoderStats& d = s.decoder;
  std::string line = "commands=" + std::to_string(s.commands) + " windows=" + std::to_string(s.windows) +
                     " invalid=" + std::to_string(d.invalid_windows) + " holds=" + std::to_string(d.holds);
  for (const auto& st : s.streams) {
    const std::string n = role_name(st.role);
    const ReaderCounters& c = st.counters;
    const auto add = [&](const char* key, long v) { line += ' ' + n + '_' + key + '=' + std::to_string(v); };
    add("samples", c.samples);
    add("lost", c.lost);
    add("bad", c.frames_bad);
    add("skipped_bytes", c.bytes_skipped);
    add("unusable", c.unusable);
    add("duplicates", c.duplicates);
    add("late", c.late);
    add("reconnects", c.reconnects);
    add("overflow", c.overflow);
    add("clock_jumps", c.clock_jumps);
    if (st.role == StreamRole::emg) add("concealed", c.concealed);
    line += rejection_fields(n, c.auth);
    add("refused_sources", c.link.refused_sources);
    add("refused_connections", c.link.refused_connections);
    add("idle_closed", c.link.idle_closed);
    add("closed_unverified", c.link.closed_by_request);
  }
  line += " rejected=" + std::to_string(d.rejected_emg + d.rejected_hand + d.rejected_forearm);
  for (const auto& [k, v] : extra) line += ' ' + k + '=' + v;
  line += " latency_p50_ms=" + milliseconds(s.latency_p50_s) + " latency_p99_ms=" + milliseconds(s.latency_p99_s);
  return line;
}

std::string status_json(const SessionStatus& s) {
  const DecoderStats& d = s.decoder;
  const auto refused = [&](StreamRole r) {
    return r == StreamRole::emg ? d.rejected_emg : r == StreamRole::hand_imu ? d.rejected_hand : d.rejected_forearm;
  };
  const auto ms = [](double v) { return std::isfinite(v) ? nlohmann::json(std::round(v * 1e5) / 100) : nlohmann::json(nullptr); };
  nlohmann::ordered_json links = nlohmann::ordered_json::array();
  for (const auto& st : s.streams) {
    const ReaderCounters& c = st.counters;
    links.push_back({{"name", role_name(st.role)},
                     {"url", st.name},
                     {"live", st.live},
                     {"rate_hz", s.period_s > 0 ? std::round(10.0 * double(st.samples_in_period) / s.period_s) / 10 : 0.0},
                     {"samples", c.samples},
                     {"lost", c.lost},
                     {"bad", c.frames_bad},
                     {"rejected", c.auth.rejected()},
                     {"concealed", c.concealed},
                     {"reconnects", c.reconnects},
                     {"late", c.late},
                     {"duplicates", c.duplicates},
                     {"overflow", c.overflow},
                     {"clock_jumps", c.clock_jumps},
                     {"refused_samples", refused(st.role)}});
  }
  nlohmann::ordered_json j = {{"links", std::move(links)},
                              {"windows", s.windows},
                              {"commands", s.commands},
                              {"invalid_windows", d.invalid_windows},
                              {"holds", d.holds},
                              {"latency_p50_ms", ms(s.period_latency_p50_s)},
                              {"latency_p99_ms", ms(s.period_latency_p99_s)}};
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);  // a URL need not be UTF-8
}

}  // namespace midhmi::online
