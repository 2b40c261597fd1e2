// Profile store write and query timings (SQLite WAL, one file in the temp directory).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>

#include "roadfleet/store/profile_store.h"

using namespace roadfleet;

namespace {

std::filesystem::path bench_file(const char* name) {
  auto p = std::filesystem::temp_directory_path() / ("roadfleet_store_bench_" + std::to_string(::getpid()) + name);
  std::filesystem::remove(p);
  std::filesystem::remove(p.string() + "-wal");
  std::filesystem::remove(p.string() + "-shm");
  return p;
}

SectionProfileRecord section(int i, std::uint32_t rev) {
  SectionProfileRecord r;
  r.section_id = "R1/fwd/" + std::to_string(i);
  r.road_id = "R1";
  r.direction = "fwd";
  r.start_m = 100.0 * i;
  r.end_m = r.start_m + 100.0;
  r.spacing_m = 0.25;
  r.elevations_m.resize(400);
  for (int k = 0; k < 400; ++k) r.elevations_m[k] = 1e-3 * std::sin(0.05 * k + i);
  r.pass_spread_m.assign(400, 1e-4);
  r.iri_m_per_km = 1.0 + 0.01 * (i % 300);
  r.iso8608_class = "A";
  r.vehicle_ids = {"veh-01", "veh-02", "veh-03"};
  r.revision = rev;
  const double lat = 53.3 + 0.001 * i;
  r.bbox = LatLonBox{lat, -6.22, lat + 0.0009, -6.2191};
  return r;
}

// One new revision of a 400-sample section per iteration (one transaction each).
void BM_PutSection(benchmark::State& state) {
  const auto file = bench_file("put");
  ProfileStore s(file);
  std::uint32_t rev = 1;
  int i = 0;
  for (auto _ : state) {
    if (i == 1000) {
      i = 0;
      ++rev;
    }
    benchmark::DoNotOptimize(s.put_section(section(i++, rev)));
  }
  state.SetItemsProcessed(state.iterations());
  std::filesystem::remove(file);
}
BENCHMARK(BM_PutSection)->Unit(benchmark::kMicrosecond);

// Queries over 1000 sections.
void BM_Query(benchmark::State& state) {
  const auto file = bench_file("query");
  ProfileStore s(file);
  for (int i = 0; i < 1000; ++i) s.put_section(section(i, 1));
  const int kind = static_cast<int>(state.range(0));
  for (auto _ : state) {
    switch (kind) {
      case 0: benchmark::DoNotOptimize(s.section("R1/fwd/500")); break;
      case 1: benchmark::DoNotOptimize(s.sections()); break;
      case 2: benchmark::DoNotOptimize(s.sections_in_bbox({53.4, -6.3, 53.41, -6.0})); break;
      default: benchmark::DoNotOptimize(s.sections_iri_above(3.5)); break;
    }
  }
  state.SetLabel(kind == 0 ? "one section" : kind == 1 ? "all 1000" : kind == 2 ? "bbox (10)" : "iri_above (~170)");
  std::filesystem::remove(file);
}
BENCHMARK(BM_Query)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMicrosecond);

}  // namespace
