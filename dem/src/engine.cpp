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

Engine::Engine(const EngineConfig& config, const GrainState& grains, const IntruderState& intruder)
    : config_(config), intruder_(intruder) {
  theory::require_positive_finite(config.time_step, "time_step");
  theory::require_positive_finite(config.grain_mass, "grain_mass");
  theory::require_positive_finite(config.skin, "skin");
  const std::size_t n = grains.size();
  if (grains.y.size() != n || grains.vx.size() != n || grains.vy.size() != n || grains.radius.size() != n)
    throw theory::InvalidParameter("grains", "state arrays of different lengths");
  x_ = grains.x;
  y_ = grains.y;
  vx_ = grains.vx;
  vy_ = grains.vy;
  radius_ = grains.radius;
  id_.resize(n);
  std::iota(id_.begin(), id_.end(), 0u);
  nx_.resize(n);
  ny_.resize(n);
  nvx_.resize(n);
  nvy_.resize(n);
  intruder_fx_.assign(n, 0.0);
  intruder_fy_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x_[i]) || !std::isfinite(y_[i]) || !std::isfinite(vx_[i]) || !std::isfinite(vy_[i]) ||
        !(radius_[i] > 0.0))
      throw theory::InvalidParameter("grains", "grain " + std::to_string(i) + " has a non-finite state or radius <= 0");
    max_radius_ = std::max(max_radius_, radius_[i]);
  }
  if (config_.threads < 1) config_.threads = 1;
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

bool Engine::needs_rebuild() const {
  const double limit = 0.25 * config_.skin * config_.skin;  // (skin / 2)^2
  const double dxi = intruder_.x - intruder_x_ref_, dyi = intruder_.y - intruder_y_ref_;
  if (intruder_.present && dxi * dxi + dyi * dyi > limit) return true;
  const std::size_t n = x_.size();
  double worst = 0.0;
#pragma omp parallel for num_threads(config_.threads) schedule(static) reduction(max : worst)
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x_[i] - x_ref_[i], dy = y_[i] - y_ref_[i];
    worst = std::max(worst, dx * dx + dy * dy);
  }
  return worst > limit;
}

void Engine::rebuild() {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = x_.size();
  const double cutoff_max = 2.0 * max_radius_ + config_.skin;
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (std::size_t i = 0; i < n; ++i) {
    x_lo = std::min(x_lo, x_[i]);
    x_hi = std::max(x_hi, x_[i]);
    y_lo = std::min(y_lo, y_[i]);
    y_hi = std::max(y_hi, y_[i]);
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
    cell_index[i] = static_cast<std::uint32_t>(cell_of(x_[i], y_[i]));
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
  permute(x_);
  permute(y_);
  permute(vx_);
  permute(vy_);
  permute(radius_);
  permute(id_);
  for (std::size_t k = 0; k < n; ++k) cell_index[k] = static_cast<std::uint32_t>(cell_of(x_[k], y_[k]));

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
          const double dx = x_[i] - x_[j], dy = y_[i] - y_[j];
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
      const double dx = x_[i] - intruder_.x, dy = y_[i] - intruder_.y;
      const double reach = intruder_.radius + radius_[i] + skin;
      if (dx * dx + dy * dy < reach * reach) intruder_candidates_.push_back(i);
    }
    std::sort(intruder_candidates_.begin(), intruder_candidates_.end(),
              [&](std::uint32_t a, std::uint32_t b) { return id_[a] < id_[b]; });
  }
  x_ref_ = x_;
  y_ref_ = y_;
  intruder_x_ref_ = intruder_.x;
  intruder_y_ref_ = intruder_.y;
  ++rebuilds_;
  rebuild_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void Engine::step() {
  if (needs_rebuild()) rebuild();
  const std::size_t n = x_.size();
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
  const double* x = x_.data();
  const double* y = y_.data();
  const double* vx = vx_.data();
  const double* vy = vy_.data();
  const double* radius = radius_.data();
  double* nx = nx_.data();
  double* ny = ny_.data();
  double* nvx = nvx_.data();
  double* nvy = nvy_.data();
  double* ifx = intruder_fx_.data();
  double* ify = intruder_fy_.data();

  // The law, inlined: f = k z^(3/2) + lambda dz/dt along the normal, clamped at zero.
  const auto normal_force = [=](double z, double z_rate) {
    const double f = k * z * std::sqrt(z) + lambda * z_rate;
    return clamped ? std::max(f, 0.0) : f;
  };

  double deepest = 0.0;
  std::size_t bad = n;  // the first grain (storage order) that left the container or went NaN
#pragma omp parallel for num_threads(config_.threads) schedule(static) reduction(max : deepest) reduction(min : bad)
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = x[i], yi = y[i], vxi = vx[i], vyi = vy[i], ri = radius[i];
    double fx = 0.0, fy = 0.0;
    for (std::uint32_t m = offset[i]; m < offset[i + 1]; ++m) {
      const std::uint32_t j = list[m];
      const double dx = xi - x[j], dy = yi - y[j];
      const double d2 = dx * dx + dy * dy;
      const double reach = ri + radius[j];
      if (d2 < reach * reach) {
        const double d = std::sqrt(d2);
        const double z = reach - d;
        const double ux = dx / d, uy = dy / d;
        // dz/dt = -(v_i - v_j) . n
        const double z_rate = -((vxi - vx[j]) * ux + (vyi - vy[j]) * uy);
        const double f = normal_force(z, z_rate);
        fx += f * ux;
        fy += f * uy;
        deepest = std::max(deepest, z);
      }
    }
    if (walls) {
      if (yi < ri) {  // floor, normal +y
        const double z = ri - yi;
        fy += normal_force(z, -vyi);
        deepest = std::max(deepest, z);
      }
      if (xi < ri) {  // left wall, normal +x
        const double z = ri - xi;
        fx += normal_force(z, -vxi);
        deepest = std::max(deepest, z);
      }
      if (xi > length - ri) {  // right wall, normal -x
        const double z = xi + ri - length;
        fx -= normal_force(z, vxi);
        deepest = std::max(deepest, z);
      }
    }
    if (intruder) {
      const double dx = xi - ix, dy = yi - iy;
      const double reach = ri + ir;
      const double d2 = dx * dx + dy * dy;
      if (d2 < reach * reach) {
        const double d = std::sqrt(d2);
        const double z = reach - d;
        const double ux = dx / d, uy = dy / d;
        const double z_rate = -((vxi - ivx) * ux + (vyi - ivy) * uy);
        const double f = normal_force(z, z_rate);
        fx += f * ux;
        fy += f * uy;
        ifx[i] = -f * ux;  // the reaction on the intruder
        ify[i] = -f * uy;
        deepest = std::max(deepest, z);
      }
    }
    const double wx = vxi + dt * (fx * inverse_mass);
    const double wy = vyi + dt * (fy * inverse_mass - gravity);
    const double px = xi + dt * wx, py = yi + dt * wy;
    nvx[i] = wx;
    nvy[i] = wy;
    nx[i] = px;
    ny[i] = py;
    // NaN fails both comparisons; the container check applies only with walls.
    const bool inside = walls ? (px > -ri && px < length + ri && py > -ri) : (px == px && py == py);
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
      out << "grain " << id_[bad] << " " << (std::isfinite(nx[bad]) && std::isfinite(ny[bad]) ? "left the container" : "has a non-finite position")
          << " at (" << nx[bad] << ", " << ny[bad] << ") m";
    } else {
      out << "an overlap of " << deepest << " m exceeds the guard " << config_.max_overlap << " m";
    }
    out << ". The step is likely too large for this stiffness and speed: try a smaller time step "
        << "(a larger time.step_factor; dt = " << dt << " s now).";
    throw EngineGuardTripped(out.str());
  }

  x_.swap(nx_);
  y_.swap(ny_);
  vx_.swap(nvx_);
  vy_.swap(nvy_);
  intruder_force_ = total;
  intruder_.x += dt * intruder_.vx;
  intruder_.y += dt * intruder_.vy;
  ++steps_;
}

GrainState Engine::state() const {
  const std::size_t n = x_.size();
  GrainState s;
  s.x.resize(n);
  s.y.resize(n);
  s.vx.resize(n);
  s.vy.resize(n);
  s.radius.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = id_[k];
    s.x[i] = x_[k];
    s.y[i] = y_[k];
    s.vx[i] = vx_[k];
    s.vy[i] = vy_[k];
    s.radius[i] = radius_[k];
  }
  return s;
}

double Engine::max_speed() const {
  double worst = 0.0;
  for (std::size_t i = 0; i < x_.size(); ++i) worst = std::max(worst, vx_[i] * vx_[i] + vy_[i] * vy_[i]);
  return std::sqrt(worst);
}

double Engine::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < x_.size(); ++i) e += vx_[i] * vx_[i] + vy_[i] * vy_[i];
  return 0.5 * config_.grain_mass * e;
}

int Engine::grain_contacts() const {
  int contacts = 0;
  for (std::size_t i = 0; i < x_.size(); ++i)
    for (std::uint32_t m = offset_[i]; m < offset_[i + 1]; ++m) {
      const std::uint32_t j = list_[m];
      if (id_[j] < id_[i]) continue;
      const double dx = x_[i] - x_[j], dy = y_[i] - y_[j];
      const double reach = radius_[i] + radius_[j];
      if (dx * dx + dy * dy < reach * reach) ++contacts;
    }
  return contacts;
}

}  // namespace addedmass::dem
