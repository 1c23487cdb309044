// What a layout for SIMD across links gives the link law, and what the
// real law's vectorised common case gets of it.
//
// The first three take every link of the RC beam's mesh 1 through the concrete
// law's common case, an intact link below its limits: the pair's geometry,
// the objective shear update, the elastic normal force, the Mohr-Coulomb
// test, and the forces the gather reads. Each also flags the links beyond
// their limits, which a real loop would hand to the full law.
// - `aos`: the data as the law has it today (dem/laws/concrete_link.cpp):
//   one struct per link for K_N, K_S, D_init and F_s, one for its forces,
//   and the law one link after the other.
// - `aos_blocked`: the same in the real loop's blocks of 64 links, their
//   geometry first.
// - `soa`: one array per component, the loop written for the compiler to
//   vectorise (`omp simd`): branch-free, the DEs' x, v and omega gathered.
// - `law_link_by_link` and `law_vectorised`: the real concrete law
//   (dem/laws/concrete_link.cpp) on the same links, with the strain-rate
//   law on: every link through the whole law, and the common case
//   vectorised across each block of 64 (the loop's default), every link
//   in the common case. Both give the
//   same bits; the second first gathers each block's link states into one
//   array per component, which `soa` has no need to do.
// All print link updates per second, the bytes an update moves and their
// share of the bandwidth bound (memory_bound.hpp; the common-case kernels
// on one thread, the law on OMP_NUM_THREADS): `soa`'s share is what the
// law's common case could reach at best. `soa` also prints the largest relative
// difference of its forces from `aos`'s: 0, since this program is built
// without FMA contraction (bench/CMakeLists.txt), so that the vector form
// rounds operation by operation as the scalar one does.
// The SIMD kernel is cloned for AVX-512, AVX2 and SSE2, and the CPU picks.
//   build/bench/bench_link_layout
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <vector>

#include "beam_assembly.hpp"
#include "memory_bound.hpp"
#include "demix/dem/cohesive_links.hpp"
#include "demix/dem/laws/concrete_link.hpp"
#include "demix/dem/link_laws.hpp"

namespace {

using demix::Vec3;

constexpr double kDt = 2e-7;  // [s], about the impact's step on mesh 1

struct Beam {
  demix::Particles p;
  demix::CohesiveLinks l;
  std::vector<double> tensile, cohesion;
};

// Mesh 1's links, the DEs moving at random up to 1 m/s and 100 rad/s, every
// shear spring loaded a little, so that every branch of the update is taken.
const Beam& beam() {
  static const Beam b = [] {
    Beam out;
    const demix::MicroMacroParams elastic{30e9, 0.21, 3.88, 2.27, 2.27};
    out.p = demix::Particles::fromAssembly(bench::beamMesh1(), 2400);
    out.l = demix::createLinks(out.p, 1.2, elastic);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (auto& v : out.p.velocity) v = Vec3(u(rng), u(rng), u(rng));
    for (auto& w : out.p.angularVelocity) w = 100 * Vec3(u(rng), u(rng), u(rng));
    for (auto& s : out.l.state) s.shearForce = Vec3(u(rng), u(rng), u(rng));
    // T and C0 times a section of 1 cm^2: no link reaches its limits here.
    out.tensile.assign(out.l.size(), 5.8e6 * 1e-4);
    out.cohesion.assign(out.l.size(), 21.86e6 * 1e-4);
    return out;
  }();
  return b;
}

constexpr double kTanPhi = 0.2679;

// Link updates a second, and their share of the bandwidth bound: bytes per
// update (memory_bound.hpp's count) against the triad on as many threads.
// `seconds`: the timed loop's wall time.
void setRate(benchmark::State& state, double seconds, double links, double bytesPerUpdate, int threads) {
  static std::map<int, double> triad;  // measured once per thread count
  if (!triad.count(threads)) triad[threads] = bench::triadBandwidth(threads);
  const double rate = links * double(state.iterations()) / seconds;
  state.counters["link_updates_per_s"] = rate;
  state.counters["bytes_per_update"] = bytesPerUpdate;
  state.counters["triad_GB_per_s"] = triad[threads] / 1e9;
  state.counters["share_of_bound"] = rate * bytesPerUpdate / triad[threads];
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Bytes of one update of the common case, counted as memory_bound.hpp does:
// per link its ends, K_N, K_S, D_init, share, T and C0 read, F_s read and
// written back, its forces and flag written; per DE x, v and omega read.
double commonCaseBytes(const Beam& b) {
  const double perLink = 2 * sizeof(int) + 6 * sizeof(double) + 2.0 * sizeof(Vec3) +
                         2.0 * (sizeof(demix::LinkForces) + sizeof(std::uint8_t));
  return perLink + 3 * sizeof(Vec3) * double(b.p.size()) / double(b.l.size());
}

// Today's layout; the geometry of `block` links first, then their law (the
// real loop's blocks at 64; 1: one link after the other).
template <std::ptrdiff_t kBlock>
void aos(benchmark::State& state) {
  const Beam& b = beam();
  std::vector<demix::LinkState> st = b.l.state;
  std::vector<demix::LinkForces> out(st.size());
  std::vector<std::uint8_t> full(st.size());
  const auto n = std::ptrdiff_t(st.size());
  const Vec3 *x = b.p.position.data(), *v = b.p.velocity.data(), *w = b.p.angularVelocity.data();
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    for (std::ptrdiff_t b0 = 0; b0 < n; b0 += kBlock) {
      const std::ptrdiff_t e = std::min(n, b0 + kBlock);
      demix::LinkGeometry geometry[kBlock];
      for (std::ptrdiff_t k = b0; k < e; ++k) geometry[k - b0] = demix::linkGeometry(x[b.l.ends[k][0]], x[b.l.ends[k][1]]);
      for (std::ptrdiff_t k = b0; k < e; ++k) {
        const int i = b.l.ends[k][0], j = b.l.ends[k][1];
        const demix::LinkGeometry& g = geometry[k - b0];
        demix::updateShear(st[k], b.l.shareI[k], g, v[i], v[j], w[i], w[j], kDt);
        const double stretch = g.length - st[k].restLength, fn = st[k].kn * stretch;
        full[k] = stretch > b.tensile[k] / st[k].kn ||
                  demix::shearRuptureSquared(st[k].shearForce.squaredNorm(), fn, b.cohesion[k], kTanPhi);
        out[k] = demix::linkForces(g, fn, st[k].shearForce);
      }
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.counters["links"] = double(n);
  setRate(state, secondsSince(t0), double(n), commonCaseBytes(b), 1);
}

// The same links, one array per component.
struct Links {
  std::vector<int> i, j;
  std::vector<double> kn, ks, rest, share, tensile, cohesion;
  std::vector<double> fsx, fsy, fsz;                 // shear force (state)
  std::vector<double> fn, fx, fy, fz, cx, cy, cz;    // forces out
  std::vector<std::uint8_t> full;
};

Links split(const Beam& b) {
  Links s;
  for (std::size_t k = 0; k < b.l.size(); ++k) {
    const demix::LinkState& st = b.l.state[k];
    s.i.push_back(b.l.ends[k][0]), s.j.push_back(b.l.ends[k][1]);
    s.kn.push_back(st.kn), s.ks.push_back(st.ks), s.rest.push_back(st.restLength), s.share.push_back(b.l.shareI[k]);
    s.tensile.push_back(b.tensile[k]), s.cohesion.push_back(b.cohesion[k]);
    s.fsx.push_back(st.shearForce.x()), s.fsy.push_back(st.shearForce.y()), s.fsz.push_back(st.shearForce.z());
  }
  const std::size_t n = s.i.size();
  for (auto* a : {&s.fn, &s.fx, &s.fy, &s.fz, &s.cx, &s.cy, &s.cz}) a->assign(n, 0.0);
  s.full.assign(n, 0);
  return s;
}

// One clone per vector width, the widest the CPU has picked at run time:
// the portable build still vectorises here, 8 lanes with AVX-512.
[[gnu::target_clones("avx512f", "avx2", "default")]] void lawSoa(Links& s, std::ptrdiff_t n, const double* x,
                                                                 const double* v, const double* w) {
  const int *I = s.i.data(), *J = s.j.data();
  const double *kn = s.kn.data(), *ks = s.ks.data(), *rest = s.rest.data(), *share = s.share.data();
  const double *tensile = s.tensile.data(), *cohesion = s.cohesion.data();
  double *fsx = s.fsx.data(), *fsy = s.fsy.data(), *fsz = s.fsz.data();
  double *fnOut = s.fn.data(), *fx = s.fx.data(), *fy = s.fy.data(), *fz = s.fz.data();
  double *cx = s.cx.data(), *cy = s.cy.data(), *cz = s.cz.data();
  std::uint8_t* full = s.full.data();
#pragma omp simd
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    const int a = 3 * I[k], c = 3 * J[k];
    const double dx = x[c] - x[a], dy = x[c + 1] - x[a + 1], dz = x[c + 2] - x[a + 2];
    const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double nx = dx / len, ny = dy / len, nz = dz / len;
    double gx = fsx[k], gy = fsy[k], gz = fsz[k];
    const double before = gx * gx + gy * gy + gz * gz;
    const double along = gx * nx + gy * ny + gz * nz;
    gx -= along * nx, gy -= along * ny, gz -= along * nz;
    const double after = gx * gx + gy * gy + gz * gz;
    // With -fno-trapping-math (bench/CMakeLists.txt) the division may run
    // on every lane, and the choice needs no branch.
    const double scale = after > 0 ? std::sqrt(before / after) : 1.0;
    gx *= scale, gy *= scale, gz *= scale;
    const double spin = 0.5 * kDt * ((w[a] + w[c]) * nx + (w[a + 1] + w[c + 1]) * ny + (w[a + 2] + w[c + 2]) * nz);
    const double tx = ny * gz - nz * gy, ty = nz * gx - nx * gz, tz = nx * gy - ny * gx;
    gx += spin * tx, gy += spin * ty, gz += spin * tz;
    const double ai = share[k] * len, aj = len - ai;
    // v_rel = (v_J - a_J w_J x n) - (v_I + a_I w_I x n)
    const double rx = (v[c] - aj * (w[c + 1] * nz - w[c + 2] * ny)) - (v[a] + ai * (w[a + 1] * nz - w[a + 2] * ny));
    const double ry = (v[c + 1] - aj * (w[c + 2] * nx - w[c] * nz)) - (v[a + 1] + ai * (w[a + 2] * nx - w[a] * nz));
    const double rz = (v[c + 2] - aj * (w[c] * ny - w[c + 1] * nx)) - (v[a + 2] + ai * (w[a] * ny - w[a + 1] * nx));
    const double rn = rx * nx + ry * ny + rz * nz;
    const double kdt = ks[k] * kDt;
    gx += kdt * (rx - rn * nx), gy += kdt * (ry - rn * ny), gz += kdt * (rz - rn * nz);
    fsx[k] = gx, fsy[k] = gy, fsz[k] = gz;
    const double stretch = len - rest[k], fn = kn[k] * stretch;
    const double limit = cohesion[k] - kTanPhi * fn;
    full[k] = (stretch > tensile[k] / kn[k]) | (limit < 0) |
                (gx * gx + gy * gy + gz * gz >= limit * limit * (1 - 1e-12));
    fnOut[k] = fn;
    fx[k] = fn * nx + gx, fy[k] = fn * ny + gy, fz[k] = fn * nz + gz;
    cx[k] = len * (ny * gz - nz * gy), cy[k] = len * (nz * gx - nx * gz), cz[k] = len * (nx * gy - ny * gx);
  }
}

// in_cache:1 takes only the first 2,048 links, whose arrays and DEs (about
// 0.3 MB) stay in the core's L2 cache: if a link costs nearly the same
// there, what bounds the kernel is its arithmetic, not the memory.
void soa(benchmark::State& state) {
  const Beam& b = beam();
  Links s = split(b);
  const auto* x = b.p.position.data()->data();
  const auto* v = b.p.velocity.data()->data();
  const auto* w = b.p.angularVelocity.data()->data();
  const auto n = state.range(0) ? std::min<std::ptrdiff_t>(2048, std::ptrdiff_t(s.i.size())) : std::ptrdiff_t(s.i.size());
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    lawSoa(s, n, x, v, w);
    benchmark::DoNotOptimize(s.fx.data());
    benchmark::ClobberMemory();
  }
  setRate(state, secondsSince(t0), double(n), commonCaseBytes(b), 1);
  // One update from the same start by both layouts: how far apart are they?
  Links once = split(b);
  lawSoa(once, std::ptrdiff_t(once.i.size()), x, v, w);
  std::vector<demix::LinkState> st = b.l.state;
  double worst = 0;
  for (std::size_t k = 0; k < st.size(); ++k) {
    const int i = b.l.ends[k][0], j = b.l.ends[k][1];
    const demix::LinkGeometry g = demix::linkGeometry(b.p.position[i], b.p.position[j]);
    demix::updateShear(st[k], b.l.shareI[k], g, b.p.velocity[i], b.p.velocity[j], b.p.angularVelocity[i],
                       b.p.angularVelocity[j], kDt);
    const demix::LinkForces f = demix::linkForces(g, st[k].kn * (g.length - st[k].restLength), st[k].shearForce);
    const Vec3 mine(once.fx[k], once.fy[k], once.fz[k]);
    worst = std::max(worst, (mine - f.forceOnI).norm() / std::max(f.forceOnI.norm(), 1e-300));
  }
  state.counters["max_rel_difference"] = worst;
  state.counters["lanes"] = __builtin_cpu_supports("avx512f") ? 8 : __builtin_cpu_supports("avx2") ? 4 : 2;
}


// The real law on the same links (concrete, the strain-rate law of
// examples/13 on), the DEs at a thousandth of the motion above: over the
// passes each shear force grows by some 10 N, far below its limit, and
// every link stays in the common case, as early in the impact, with no
// reset between passes to time.
template <void (*kUpdate)(demix::CohesiveLinks&, const demix::Particles&, double)>
void law(benchmark::State& state) {
  const Beam& b = beam();
  demix::Particles slow = b.p;
  for (auto& v : slow.velocity) v *= 1e-3;
  for (auto& w : slow.angularVelocity) w *= 1e-3;
  demix::CohesiveLinks l = b.l;
  demix::StrainRateLaw rate{true, 1e-5, 1, 0.025, 1.0 / 3, 0.01};
  demix::enableFracture(l, slow, {5.8e6, 21.86e6, 0.2618, 5.82}, rate, 0.2618);
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    kUpdate(l, slow, kDt);
    benchmark::ClobberMemory();
  }
  state.counters["broken"] = double(l.fracture.n_broken());
  state.counters["softened"] = double(std::count_if(l.fracture.maxStretch.begin(), l.fracture.maxStretch.end(),
                                                    [](double m) { return m > 0; }));
  setRate(state, secondsSince(t0), double(l.size()), bench::bytesPerLinkUpdate(l, slow.size()).law, omp_get_max_threads());
}

}  // namespace

BENCHMARK(aos<1>)->Name("aos")->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(aos<64>)->Name("aos_blocked")->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(soa)->ArgName("in_cache")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(law<demix::updateConcreteLinksLinkByLink>)->Name("law_link_by_link")->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(law<demix::updateConcreteLinks>)->Name("law_vectorised")->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_MAIN();
