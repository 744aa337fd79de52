-- wrk script for bench/rest: POST one point per request to .../surrogates/{objective}/predict and print
-- the figures in one machine-readable line (wrk's own latency table rounds them).
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
wrk.body = os.getenv("PREDICT_BODY") or '{"points": [{"St": 0.2, "h_s_star": 0.001}]}'

function done(summary, latency, requests)
  local e = summary.errors
  io.write(string.format(
    "WRK requests=%d duration_us=%d p50_us=%d p99_us=%d max_us=%d connect=%d read=%d write=%d status=%d timeout=%d\n",
    summary.requests, summary.duration, latency:percentile(50), latency:percentile(99), latency.max,
    e.connect, e.read, e.write, e.status, e.timeout))
end
