// Google Benchmark micro-benchmarks of the step's building blocks on the benchmark dam break
// (makeBenchDamBreak, 3D) at two sizes: grid build, neighbour-list build, density pass, force
// pass. Run with `make bench`; whole-step figures come from `sphkit bench`.
#include <benchmark/benchmark.h>

#include "sph/scene/builtin_scenes.hpp"

namespace {

std::unique_ptr<sph::WcsphSolver<3>> prepared(std::size_t n) {
  auto s = sph::makeBenchDamBreak<3>(n);
  for (int k = 0; k < 3; ++k) s->step();  // sorted by cell, lists and densities in place
  s->resetAcceleration();
  s->gridSearch();
  s->densityAndPressure();
  return s;
}

void gridBuild(benchmark::State& state) {
  auto s = prepared(static_cast<std::size_t>(state.range(0)));
  sph::UniformGrid<3> grid;
  for (auto _ : state) {
    grid.build(s->particles().position, s->params().supportRadius);
    benchmark::DoNotOptimize(grid.sortedIndices().data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(s->particles().size()));
}

void neighborList(benchmark::State& state) {
  auto s = prepared(static_cast<std::size_t>(state.range(0)));
  sph::CompactNeighborList<3> list;
  for (auto _ : state) {
    list.build(s->grid(), s->particles().position);
    benchmark::DoNotOptimize(list.totalNeighbors());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(s->particles().size()));
}

void densityPass(benchmark::State& state) {
  auto s = prepared(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    s->densityAndPressure();
    benchmark::DoNotOptimize(s->particles().density.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(s->particles().size()));
}

void forcePass(benchmark::State& state) {
  auto s = prepared(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    s->resetAcceleration();
    s->viscosityAndPressureAcceleration();
    benchmark::DoNotOptimize(s->particles().acceleration.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(s->particles().size()));
}

}  // namespace

BENCHMARK(gridBuild)->Arg(50'653)->Arg(405'224)->Unit(benchmark::kMillisecond);
BENCHMARK(neighborList)->Arg(50'653)->Arg(405'224)->Unit(benchmark::kMillisecond);
BENCHMARK(densityPass)->Arg(50'653)->Arg(405'224)->Unit(benchmark::kMillisecond);
BENCHMARK(forcePass)->Arg(50'653)->Arg(405'224)->Unit(benchmark::kMillisecond);
