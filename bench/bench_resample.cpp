// Resampling throughput (no I/O): the conversions of the README's speed table, on
// generated maps. Run: build/bench/bench_resample [--benchmark_filter=...]
#include <benchmark/benchmark.h>
#include <envmap/analysis/environment.h>
#include <envmap/core/layout.h>
#include <envmap/core/resample.h>

#include <map>
#include <memory>

using namespace envmap;

namespace {

struct Source {
    std::unique_ptr<Layout> layout;
    Image image;
};

// Generated once per layout and size: the procedural sky at 1 sample per texel.
const Source& source(LayoutKind k, int size) {
    static std::map<std::pair<int, int>, Source> cache;
    auto key = std::make_pair(static_cast<int>(k), size);
    auto it = cache.find(key);
    if (it == cache.end()) {
        Source s;
        s.layout =
            makeLayout(LayoutSpec::withSize(k, size, Convention::GL, CubeArrangement::HStrip));
        s.image = rasterize(proceduralSky(), *s.layout, 1);
        it = cache.emplace(key, std::move(s)).first;
    }
    return it->second;
}

void convert(benchmark::State& st, LayoutKind from, int fromSize, LayoutKind to, int toSize,
             Filter f, bool exactMap = false) {
    const Source& src = source(from, fromSize);
    // Cubes as six faces side by side (hstrip): no empty cross cells in the count.
    auto dst =
        makeLayout(LayoutSpec::withSize(to, toSize, Convention::GL, CubeArrangement::HStrip));
    ResampleOptions o;
    o.filter = f;
    o.exactMap = exactMap;
    o.threads = static_cast<int>(st.range(0));
    for (auto _ : st) {
        ResampleResult r = resample(src.image, *src.layout, *dst, o);
        benchmark::DoNotOptimize(r.image.pixels.data());
    }
    st.counters["Mtexel/s"] = benchmark::Counter(double(dst->width()) * dst->height() / 1e6,
                                                 benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

// 4096x2048 float RGB lat-long -> six 1024 faces (the README's headline conversion)
BENCHMARK_CAPTURE(convert, latlong4096_to_cube1024_area, LayoutKind::LatLong, 2048,
                  LayoutKind::Cube, 1024, Filter::Area)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// The same with the mip-map filter (--filter fast).
BENCHMARK_CAPTURE(convert, latlong4096_to_cube1024_fast, LayoutKind::LatLong, 2048,
                  LayoutKind::Cube, 1024, Filter::Fast)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// The exact area integral at 1:1 (--filter exact: the gather), and magnifying.
BENCHMARK_CAPTURE(convert, latlong4096_to_cube1024_exact, LayoutKind::LatLong, 2048,
                  LayoutKind::Cube, 1024, Filter::Exact)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(convert, cube1024_to_latlong4096_exact, LayoutKind::Cube, 1024,
                  LayoutKind::LatLong, 2048, Filter::Exact)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// Minification: 16x and 32x (the exact area filter's fixed-point path), exact and fast.
BENCHMARK_CAPTURE(convert, latlong4096_to_cube256_area, LayoutKind::LatLong, 2048, LayoutKind::Cube,
                  256, Filter::Area)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(convert, latlong4096_to_cube256_fast, LayoutKind::LatLong, 2048, LayoutKind::Cube,
                  256, Filter::Fast)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(convert, latlong4096_to_cube64_area, LayoutKind::LatLong, 2048, LayoutKind::Cube,
                  64, Filter::Area)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// The same with every tap's source position evaluated exactly (the reference path).
BENCHMARK_CAPTURE(convert, latlong4096_to_cube1024_area_exactmap, LayoutKind::LatLong, 2048,
                  LayoutKind::Cube, 1024, Filter::Fast, true)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(convert, latlong4096_to_cube1024_bilinear, LayoutKind::LatLong, 2048,
                  LayoutKind::Cube, 1024, Filter::Bilinear)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(convert, cube1024_to_latlong4096_area, LayoutKind::Cube, 1024,
                  LayoutKind::LatLong, 2048, Filter::Area)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(convert, angular1000_to_cube512_area, LayoutKind::Angular, 1000, LayoutKind::Cube,
                  512, Filter::Area)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The same probe gathered exactly (8 shared symmetries; the rim point splits footprints).
BENCHMARK_CAPTURE(convert, angular1000_to_cube512_exact, LayoutKind::Angular, 1000,
                  LayoutKind::Cube, 512, Filter::Exact)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
