// Reports decoded per second through descriptor-driven or vendor parsing, stroke
// segmentation and normalization, over the recordings (the target: ≥ 20 M/s).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "hid/decode.hpp"
#include "support/traces.hpp"

using namespace sketch;
using namespace sketch::hid;

namespace {

struct Loaded {
  TraceDevice device;
  DecodeOptions options;
};

std::vector<Loaded> load_all() {
  std::vector<Loaded> out;
  for (const auto& p : test::all_recordings()) {
    TraceReadOptions ro;
    ro.allow_missing_descriptor = true;
    auto t = read_trace_file(p.string(), ro);
    if (!t) continue;
    Loaded l;
    l.device = t->devices.at(0);
    if (const auto h = test::recording_hints(p); !h.protocol.empty())
      l.options.protocol = h.protocol, l.options.vendor_id = h.vendor_id, l.options.product_id = h.product_id;
    l.options.use_libwacom = false;
    out.push_back(std::move(l));
  }
  return out;
}

// Parser + segmenter over every report of every recording (descriptor parsing happens
// once per device, as in the daemon).
void BM_DecodeReports(benchmark::State& state) {
  const auto traces = load_all();
  if (traces.empty()) {
    state.SkipWithError("no recordings");
    return;
  }
  std::vector<std::unique_ptr<DeviceDecoder>> decoders;
  std::size_t undecodable = 0;
  for (const auto& t : traces) {
    std::string why;
    decoders.push_back(DeviceDecoder::create(t.device, 1, t.options, why));
    undecodable += !decoders.back();
  }
  std::vector<TabletEvent> events;
  events.reserve(1 << 16);
  std::size_t reports = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < traces.size(); ++i) {
      if (!decoders[i]) continue;
      const TraceDevice& d = traces[i].device;
      for (const TraceEvent& e : d.events) {
        decoders[i]->feed(d.data(e), e.t_us, events);
        if (events.size() > 1024) events.clear();  // drained like the daemon does
      }
      reports += d.events.size();
    }
    benchmark::DoNotOptimize(events.data());
  }
  state.counters["reports/s"] = benchmark::Counter(static_cast<double>(reports), benchmark::Counter::kIsRate);
  state.counters["recordings"] = static_cast<double>(traces.size() - undecodable);
  state.counters["undecodable"] = static_cast<double>(undecodable);
}

// The whole path including descriptor parsing and the decoder set-up, per trace.
void BM_DecodeTraceWhole(benchmark::State& state) {
  const auto traces = load_all();
  std::size_t reports = 0;
  for (auto _ : state) {
    for (const auto& t : traces) {
      Trace tr;
      tr.devices.push_back(t.device);
      Decoded d = decode_trace(tr, t.options);
      reports += t.device.events.size();
      benchmark::DoNotOptimize(d);
    }
  }
  state.counters["reports/s"] = benchmark::Counter(static_cast<double>(reports), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_DecodeReports)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DecodeTraceWhole)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
