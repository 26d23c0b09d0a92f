#include "addedmass/dem/engine.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "addedmass/theory/error.hpp"

namespace addedmass::dem {
namespace {
// The neighbour list holds at most this many grains per grain (a disk of diameter
// 0.8 d to 1.2 d has at most ~12 within 1.4 d); rebuild() checks it.
constexpr std::uint32_t kMaxNeighbours = 32;
}  // namespace

Engine::Engine(const EngineConfig& config, const GrainState& grains, const IntruderState& intruder)
    : config_(config), intruder_(intruder) {
  theory::require_positive_finite(config.time_step, "time_step");
  theory::require_positive_finite(config.grain_mass, "grain_mass");
  theory::require_positive_finite(config.skin, "skin");
  const std::size_t n = grains.size();
  if (grains.y.size() != n || grains.vx.size() != n || grains.vy.size() != n || grains.radius.size() != n)
    throw theory::InvalidParameter("grains", "state arrays of different lengths");
  now_.resize(n);
  next_.resize(n);
  for (std::size_t i = 0; i < n; ++i) now_[i] = {grains.x[i], grains.y[i], grains.vx[i], grains.vy[i]};
  radius_ = grains.radius;
  id_.resize(n);
  std::iota(id_.begin(), id_.end(), 0u);
  intruder_fx_.assign(n, 0.0);
  intruder_fy_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const Kinematics& k = now_[i];
    if (!std::isfinite(k.x) || !std::isfinite(k.y) || !std::isfinite(k.vx) || !std::isfinite(k.vy) || !(radius_[i] > 0.0))
      throw theory::InvalidParameter("grains", "grain " + std::to_string(i) + " has a non-finite state or radius <= 0");
    max_radius_ = std::max(max_radius_, radius_[i]);
  }
  // A thread per 2,000 grains at most: below that the fork and join of every step cost more
  // than the work they share. Results do not depend on the count.
  config_.threads = std::max(1, std::min(config_.threads, static_cast<int>(n / 2000)));
  rebuild();
}

void Engine::set_intruder_velocity(double vx, double vy) {
  intruder_.vx = vx;
  intruder_.vy = vy;
}

void Engine::set_intruder_position(double x, double y) {
  intruder_.x = x;
  intruder_.y = y;
}

void Engine::rebuild() {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = now_.size();
  const double cutoff_max = 2.0 * max_radius_ + config_.skin;
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (const Kinematics& k : now_) {
    x_lo = std::min(x_lo, k.x);
    x_hi = std::max(x_hi, k.x);
    y_lo = std::min(y_lo, k.y);
    y_hi = std::max(y_hi, k.y);
  }
  if (n == 0) x_lo = x_hi = y_lo = y_hi = 0.0;
  const double cell = cutoff_max;
  const auto columns = static_cast<std::size_t>(std::floor((x_hi - x_lo) / cell)) + 1;
  const auto rows = static_cast<std::size_t>(std::floor((y_hi - y_lo) / cell)) + 1;
  const auto cell_of = [&](double x, double y) {
    const auto cx = std::min(columns - 1, static_cast<std::size_t>((x - x_lo) / cell));
    const auto cy = std::min(rows - 1, static_cast<std::size_t>((y - y_lo) / cell));
    return cy * columns + cx;
  };

  // Counting sort by cell (row-major): neighbours in space become neighbours in memory.
  std::vector<std::uint32_t> cell_index(n), cell_start(columns * rows + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_index[i] = static_cast<std::uint32_t>(cell_of(now_[i].x, now_[i].y));
    ++cell_start[cell_index[i] + 1];
  }
  std::partial_sum(cell_start.begin(), cell_start.end(), cell_start.begin());
  std::vector<std::uint32_t> order(n);
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill[cell_index[i]]++] = static_cast<std::uint32_t>(i);
  }
  const auto permute = [&](auto& v) {
    auto copy = v;
    for (std::size_t k = 0; k < n; ++k) v[k] = copy[order[k]];
  };
  permute(now_);
  permute(radius_);
  permute(id_);
  for (std::size_t k = 0; k < n; ++k) cell_index[k] = static_cast<std::uint32_t>(cell_of(now_[k].x, now_[k].y));

  // Full neighbour list, two passes (count, fill), each grain's neighbours sorted by id.
  const double skin = config_.skin;
  std::vector<std::uint32_t> count(n + 1, 0);
  const auto visit = [&](std::size_t i, auto&& emit) {
    const std::size_t c = cell_index[i];
    const std::size_t cx = c % columns, cy = c / columns;
    for (std::size_t yy = cy > 0 ? cy - 1 : 0; yy <= std::min(rows - 1, cy + 1); ++yy)
      for (std::size_t xx = cx > 0 ? cx - 1 : 0; xx <= std::min(columns - 1, cx + 1); ++xx) {
        const std::size_t cc = yy * columns + xx;
        for (std::uint32_t j = cell_start[cc]; j < cell_start[cc + 1]; ++j) {
          if (j == i) continue;
          const double dx = now_[i].x - now_[j].x, dy = now_[i].y - now_[j].y;
          const double reach = radius_[i] + radius_[j] + skin;
          if (dx * dx + dy * dy < reach * reach) emit(j);
        }
      }
  };
#pragma omp parallel for num_threads(config_.threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t k = 0;
    visit(i, [&](std::uint32_t) { ++k; });
    count[i + 1] = k;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (count[i + 1] > kMaxNeighbours)
      throw EngineGuardTripped("grain " + std::to_string(id_[i]) + " has " + std::to_string(count[i + 1]) +
                               " neighbours within the skin, more than " + std::to_string(kMaxNeighbours) +
                               ": the grains have collapsed onto each other");
  offset_.assign(n + 1, 0);
  std::partial_sum(count.begin(), count.end(), offset_.begin());
  list_.resize(offset_[n]);
#pragma omp parallel for num_threads(config_.threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t k = offset_[i];
    visit(i, [&](std::uint32_t j) { list_[k++] = j; });
    std::sort(list_.begin() + offset_[i], list_.begin() + offset_[i + 1],
              [&](std::uint32_t a, std::uint32_t b) { return id_[a] < id_[b]; });
  }

  intruder_candidates_.clear();
  if (intruder_.present) {
    for (std::uint32_t i = 0; i < n; ++i) {
      const double dx = now_[i].x - intruder_.x, dy = now_[i].y - intruder_.y;
      const double reach = intruder_.radius + radius_[i] + skin;
      if (dx * dx + dy * dy < reach * reach) intruder_candidates_.push_back(i);
    }
    std::sort(intruder_candidates_.begin(), intruder_candidates_.end(),
              [&](std::uint32_t a, std::uint32_t b) { return id_[a] < id_[b]; });
  }
  x_ref_.resize(n);
  y_ref_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    x_ref_[i] = now_[i].x;
    y_ref_[i] = now_[i].y;
  }
  rebuild_due_ = false;
  intruder_x_ref_ = intruder_.x;
  intruder_y_ref_ = intruder_.y;
  ++rebuilds_;
  rebuild_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void Engine::step() {
  // The intruder's own displacement also counts against the skin.
  const double limit = 0.25 * config_.skin * config_.skin;  // (skin / 2)^2
  const double dxi = intruder_.x - intruder_x_ref_, dyi = intruder_.y - intruder_y_ref_;
  if (rebuild_due_ || (intruder_.present && dxi * dxi + dyi * dyi > limit)) rebuild();
  const std::size_t n = now_.size();
  const double dt = config_.time_step;
  const double inverse_mass = 1.0 / config_.grain_mass;
  const double gravity = config_.gravity;
  const double k = config_.contact.elastic.stiffness;
  const double lambda = config_.contact.damping.coefficient;
  const bool clamped = config_.contact.rule == EndOfContact::clamped;
  const double length = config_.container_length;
  const bool walls = config_.walls;
  const bool intruder = intruder_.present;
  const double ix = intruder_.x, iy = intruder_.y, ivx = intruder_.vx, ivy = intruder_.vy;
  const double ir = intruder_.radius;
  const std::uint32_t* offset = offset_.data();
  const std::uint32_t* list = list_.data();
  const Kinematics* now = now_.data();
  Kinematics* next = next_.data();
  const double* radius = radius_.data();
  const double* x_ref = x_ref_.data();
  const double* y_ref = y_ref_.data();
  double* ifx = intruder_fx_.data();
  double* ify = intruder_fy_.data();

  // The law, inlined: f = k z^(3/2) + lambda dz/dt along the normal, clamped at zero.
  const auto contact_force = [=](double z, double z_rate) {
    const double f = k * z * std::sqrt(z) + lambda * z_rate;
    return clamped ? std::max(f, 0.0) : f;
  };

  double deepest = 0.0, moved = 0.0;
  std::size_t bad = n;  // the first grain (storage order) that left the container or went NaN
#pragma omp parallel for num_threads(config_.threads) schedule(static) \
    reduction(max : deepest, moved) reduction(min : bad)
  for (std::size_t i = 0; i < n; ++i) {
    const Kinematics gi = now[i];
    const double ri = radius[i];
    double fx = 0.0, fy = 0.0;
    // In id order; a pair out of contact adds exactly zero, so the sum does not depend
    // on which non-contacts the list holds.
    // First the slots in contact, found without a branch (a quarter of the neighbours in a
    // settled bed are not, in no pattern a predictor could learn), then the law for those,
    // in the list's order.
    std::uint32_t touching[kMaxNeighbours];
    std::uint32_t count = 0;
    const std::uint32_t begin = offset[i], end = offset[i + 1];
    for (std::uint32_t m = begin; m < end; ++m) {
      const std::uint32_t j = list[m];
      const double dx = gi.x - now[j].x, dy = gi.y - now[j].y;
      const double reach = ri + radius[j];
      touching[count] = j;
      count += (dx * dx + dy * dy < reach * reach) ? 1u : 0u;
    }
    for (std::uint32_t c = 0; c < count; ++c) {
      const std::uint32_t j = touching[c];
      const Kinematics& gj = now[j];
      const double dx = gi.x - gj.x, dy = gi.y - gj.y;
      const double reach = ri + radius[j];
      const double d = std::sqrt(dx * dx + dy * dy);
      const double z = reach - d;
      const double inverse_d = 1.0 / d;
      const double ux = dx * inverse_d, uy = dy * inverse_d;
      // dz/dt = -(v_i - v_j) . n
      const double z_rate = -((gi.vx - gj.vx) * ux + (gi.vy - gj.vy) * uy);
      const double f = contact_force(z, z_rate);
      fx += f * ux;
      fy += f * uy;
      deepest = std::max(deepest, z);
    }
    if (walls) {  // branches: few grains touch a wall, and the roots are not free
      const double floor = ri - gi.y, left = ri - gi.x, right = gi.x + ri - length;
      if (floor > 0.0) fy += contact_force(floor, -gi.vy);  // floor, normal +y
      if (left > 0.0) fx += contact_force(left, -gi.vx);    // left wall, normal +x
      if (right > 0.0) fx -= contact_force(right, gi.vx);   // right wall, normal -x
      deepest = std::max(deepest, std::max(floor, std::max(left, right)));
    }
    if (intruder) {
      const double dx = gi.x - ix, dy = gi.y - iy;
      const double reach = ri + ir;
      const double d2 = dx * dx + dy * dy;
      if (d2 < reach * reach) {  // rare: a branch is cheaper than the arithmetic
        const double d = std::sqrt(d2);
        const double z = reach - d;
        const double ux = dx / d, uy = dy / d;
        const double z_rate = -((gi.vx - ivx) * ux + (gi.vy - ivy) * uy);
        const double f = contact_force(z, z_rate);
        fx += f * ux;
        fy += f * uy;
        ifx[i] = -f * ux;  // the reaction on the intruder
        ify[i] = -f * uy;
        deepest = std::max(deepest, z);
      }
    }
    Kinematics g;
    g.vx = gi.vx + dt * (fx * inverse_mass);
    g.vy = gi.vy + dt * (fy * inverse_mass - gravity);
    g.x = gi.x + dt * g.vx;
    g.y = gi.y + dt * g.vy;
    next[i] = g;
    const double mx = g.x - x_ref[i], my = g.y - y_ref[i];
    moved = std::max(moved, mx * mx + my * my);
    // NaN fails both comparisons; the container check applies only with walls.
    const bool inside = walls ? (g.x > -ri && g.x < length + ri && g.y > -ri) : (g.x == g.x && g.y == g.y);
    if (!inside) bad = std::min(bad, i);
  }

  // The force on the intruder, summed over candidates in id order.
  IntruderForce total;
  for (std::uint32_t c : intruder_candidates_) {
    if (ifx[c] != 0.0 || ify[c] != 0.0) {
      total.fx += ifx[c];
      total.fy += ify[c];
      ++total.contacts;
      ifx[c] = 0.0;
      ify[c] = 0.0;
    }
  }

  if (bad < n || !(deepest <= config_.max_overlap)) {
    std::ostringstream out;
    out.precision(6);
    out << "step " << steps_ << " (t = " << time() << " s): ";
    if (bad < n) {
      out << "grain " << id_[bad] << " "
          << (std::isfinite(next[bad].x) && std::isfinite(next[bad].y) ? "left the container" : "has a non-finite position")
          << " at (" << next[bad].x << ", " << next[bad].y << ") m";
    } else {
      out << "an overlap of " << deepest << " m exceeds the guard " << config_.max_overlap << " m";
    }
    out << ". The step is likely too large for this stiffness and speed: try a smaller time step "
        << "(a larger time.step_factor; dt = " << dt << " s now).";
    throw EngineGuardTripped(out.str());
  }

  now_.swap(next_);
  rebuild_due_ = moved > limit;
  intruder_force_ = total;
  intruder_.x += dt * intruder_.vx;
  intruder_.y += dt * intruder_.vy;
  ++steps_;
}

GrainState Engine::state() const {
  const std::size_t n = now_.size();
  GrainState s;
  s.x.resize(n);
  s.y.resize(n);
  s.vx.resize(n);
  s.vy.resize(n);
  s.radius.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = id_[k];
    s.x[i] = now_[k].x;
    s.y[i] = now_[k].y;
    s.vx[i] = now_[k].vx;
    s.vy[i] = now_[k].vy;
    s.radius[i] = radius_[k];
  }
  return s;
}

double Engine::max_speed() const {
  double worst = 0.0;
  for (const Kinematics& k : now_) worst = std::max(worst, k.vx * k.vx + k.vy * k.vy);
  return std::sqrt(worst);
}

double Engine::kinetic_energy() const {
  double e = 0.0;
  for (const Kinematics& k : now_) e += k.vx * k.vx + k.vy * k.vy;
  return 0.5 * config_.grain_mass * e;
}

int Engine::grain_contacts() const {
  int contacts = 0;
  for (std::size_t i = 0; i < now_.size(); ++i)
    for (std::uint32_t m = offset_[i]; m < offset_[i + 1]; ++m) {
      const std::uint32_t j = list_[m];
      if (id_[j] < id_[i]) continue;
      const double dx = now_[i].x - now_[j].x, dy = now_[i].y - now_[j].y;
      const double reach = radius_[i] + radius_[j];
      if (dx * dx + dy * dy < reach * reach) ++contacts;
    }
  return contacts;
}

EngineCollision collide_in_engine(double diameter, double mass, const NormalContact& contact, double speed, double time_step,
                                  double max_overlap) {
  const double r = diameter / 2;
  GrainState g;
  // On the x axis, a hair apart, approaching at `speed`.
  g.x = {-r - 1e-9, r + 1e-9};
  g.y = {0.0, 0.0};
  g.vx = {0.5 * speed, -0.5 * speed};
  g.vy = {0.0, 0.0};
  g.radius = {r, r};
  EngineConfig config;
  config.time_step = time_step;
  config.grain_mass = mass;
  config.contact = contact;
  config.gravity = 0.0;
  config.walls = false;
  config.container_length = 1.0;
  config.skin = 0.2 * diameter;
  config.max_overlap = max_overlap;
  Engine engine(config, g, IntruderState{});
  EngineCollision c;
  long touching = 0;
  bool met = false;
  while (c.steps < 100'000'000) {
    const double before = engine.state().vx[0];
    engine.step();
    ++c.steps;
    const auto s = engine.state();
    const bool acting = s.vx[0] != before;
    if (acting) {
      met = true;
      ++touching;
    }
    if (met && !acting && s.x[1] - s.x[0] >= 2 * r) break;
  }
  const auto s = engine.state();
  c.restitution = (s.vx[1] - s.vx[0]) / speed;
  c.contact_time = static_cast<double>(touching) * time_step;
  return c;
}

}  // namespace addedmass::dem
