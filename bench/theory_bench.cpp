// ns per C_AM: the closed forms, every quadrature method, and auto against a plain
// hand-written 2-node Gauss-Laguerre rule (the floor for the exponential field), with the
// ratios printed at the end from this one run.
#include <benchmark/benchmark.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>

#include "addedmass/theory/closed_form.hpp"
#include "addedmass/theory/quadrature.hpp"

namespace {
using namespace addedmass::theory;

// Alphas cycled through so that nothing is constant-folded.
constexpr double kAlphas[] = {0.25, 0.3, 1e-6, 1e6, 0.07, 3.0, 1e-12, 1e12};

void BM_ClosedFormCylinder(benchmark::State& state) {
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(cam_cylinder(kAlphas[i++ & 7]));
}
BENCHMARK(BM_ClosedFormCylinder);

void BM_ClosedFormSphere(benchmark::State& state) {
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(cam_sphere(kAlphas[i++ & 7]));
}
BENCHMARK(BM_ClosedFormSphere);

// The baseline: integral_0^inf q [1 + (b - 1 + t)^2] (1 + q t) e^{-2t} dt with the two
// nodes t = 1 -+ 1/sqrt(2) and weights (2 +- sqrt(2))/8, written out by hand.
double plain_two_node_laguerre(double alpha) {
  const double q = 2.0 * alpha, b = 1.0 / q;
  const double s = std::sqrt(0.5);
  const double t1 = 1.0 - s, t2 = 1.0 + s;
  const double w1 = (2.0 + std::sqrt(2.0)) / 8.0, w2 = (2.0 - std::sqrt(2.0)) / 8.0;
  const auto g = [&](double t) {
    const double a = (b - 1.0) + t;
    return q * (1.0 + a * a) * (1.0 + q * t);
  };
  return w1 * g(t1) + w2 * g(t2);
}

void BM_PlainTwoNodeGaussLaguerre(benchmark::State& state) {
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(plain_two_node_laguerre(kAlphas[i++ & 7]));
}
BENCHMARK(BM_PlainTwoNodeGaussLaguerre);

void BM_Method(benchmark::State& state, Method method, int dimension, bool timing) {
  std::vector<std::unique_ptr<VelocityField>> fields;
  for (double a : kAlphas) fields.push_back(make_exponential_field(a, dimension));
  QuadratureOptions options;
  options.relative_tolerance = 1e-10;
  options.measure_time = timing;
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(integrate_cam(*fields[i++ & 7], method, options).cam);
}

void BM_AutoIncludingFieldConstruction(benchmark::State& state) {
  QuadratureOptions options;
  options.measure_time = false;
  std::size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(integrate_cam(*make_exponential_field(kAlphas[i++ & 7], 2), Method::automatic, options).cam);
}
BENCHMARK(BM_AutoIncludingFieldConstruction);

void BM_PotentialAuto(benchmark::State& state) {
  const auto field = make_potential_field(2);
  QuadratureOptions options;
  options.measure_time = false;
  for (auto _ : state) benchmark::DoNotOptimize(integrate_cam(*field, Method::automatic, options).cam);
}
BENCHMARK(BM_PotentialAuto);

void BM_TableAuto(benchmark::State& state) {
  const auto exact = make_exponential_field(0.3, 2);
  FieldTable table = sample_field(*exact, static_cast<int>(state.range(0)), 9.0);
  const auto field = make_tabulated_field(table);
  QuadratureOptions options;
  options.measure_time = false;
  for (auto _ : state) benchmark::DoNotOptimize(integrate_cam(*field, Method::automatic, options).cam);
}
BENCHMARK(BM_TableAuto)->Arg(101)->Arg(1001);

// Collects ns per iteration by name, to print ratios from this run.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> ns;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) ns[r.benchmark_name()] = r.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  for (Method m : all_methods())
    for (int dim : {2, 3})
      benchmark::RegisterBenchmark((std::string("BM_Method/") + std::string(method_name(m)) + "/dim" + std::to_string(dim)).c_str(),
                                   BM_Method, m, dim, false);
  for (int dim : {2, 3}) {
    benchmark::RegisterBenchmark(("BM_Method/auto/dim" + std::to_string(dim)).c_str(), BM_Method, Method::automatic, dim, false);
    benchmark::RegisterBenchmark(("BM_Method/auto-timed/dim" + std::to_string(dim)).c_str(), BM_Method, Method::automatic, dim, true);
  }
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const auto& ns = reporter.ns;
  const auto base = ns.find("BM_PlainTwoNodeGaussLaguerre");
  if (base == ns.end()) return 0;
  std::cout << "\nRatios to the plain 2-node Gauss-Laguerre rule (" << std::setprecision(3) << base->second
            << " ns), from this run:\n";
  for (const auto& [name, t] : ns)
    if (name != base->first) std::cout << "  " << std::left << std::setw(44) << name << std::right << std::setw(10) << t / base->second << "\n";
  benchmark::Shutdown();
  return 0;
}
