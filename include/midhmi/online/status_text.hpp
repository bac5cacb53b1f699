#pragma once
// A session's figures as the text `midhmi serve` prints: a status line per
// period and a summary of key=value pairs at the end (docs/decoder.md), so
// that a program that runs a Session logs what serve logs.
#include <string>
#include <utility>
#include <vector>

#include "midhmi/online/session.hpp"

namespace midhmi::online {

/// "emg 2000/s hand 400/s forearm 400/s | lost 0 0 0 bad 0 0 0 rejected 0 0 0 | windows 27/s, invalid 0 | latency p50 2.3 ms, p99 5.4 ms"
std::string status_line(const SessionStatus& s);

/// "commands=N windows=N invalid=N holds=N emg_samples=N emg_lost=N ... rejected=N <extra> latency_p50_ms=X latency_p99_ms=X":
/// per stream its samples, lost, bad, skipped_bytes, unusable, duplicates,
/// late, reconnects and overflow (and the sEMG's concealed), then its
/// authentication counters (authenticated and each rejection reason) and
/// what its endpoint refused or closed; `extra` pairs (a sink's own
/// counters) go before the latencies.
std::string summary_line(const SessionStatus& s, const std::vector<std::pair<std::string, std::string>>& extra = {});

/// The same figures as one JSON object (the console's `links` event,
/// docs/console.md): {"links":[{"name","url","live","rate_hz","samples",
/// "lost","bad","rejected","concealed","reconnects","late","duplicates",
/// "overflow","refused_samples"}...],"windows","commands",
/// "invalid_windows","holds","latency_p50_ms","latency_p99_ms"}, the rate
/// and the latencies over the period; a latency not known is null.
std::string status_json(const SessionStatus& s);

/// Seconds as milliseconds with two decimals, "-" when not finite.
std::string milliseconds(double s);

}  // namespace midhmi::online
