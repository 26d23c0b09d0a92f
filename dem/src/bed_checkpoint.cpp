#include <filesystem>

#include "addedmass/core/files.hpp"
#include "addedmass/core/binary.hpp"
#include "addedmass/core/checksum.hpp"
#include "addedmass/core/error.hpp"
#include "detail/bed_parts.hpp"
#include "detail/run_parts.hpp"

namespace addedmass::dem {
namespace detail {
namespace {
constexpr char kPreparationMagic[8] = {'A', 'M', 'B', 'P', 'R', 'E', 'P', '\n'};
// 2: the rest check's sums; 3: the grains' z and vz; 4: the frictional contacts' history
// (a checkpoint of an older version is not followed: its bed is prepared again).
constexpr std::uint32_t kPreparationFileVersion = 4;

void put_settled(core::BinaryWriter& w, const Settled& s) {
  model::put_grains(w, s.grains);
  model::put_grains_z(w, s.grains);
  w.put(s.time);
  w.put(static_cast<std::uint8_t>(s.settled));
  w.put(static_cast<std::int32_t>(s.contacts));
  model::put_history(w, s.history);
}

Settled get_settled(core::BinaryReader& r, const std::string& file) {
  Settled s;
  s.grains = model::get_grains(r, file);
  model::get_grains_z(r, s.grains, file);
  s.time = r.get<double>();
  s.settled = r.get<std::uint8_t>() != 0;
  s.contacts = r.get<std::int32_t>();
  s.history = model::get_history(r, file);
  return s;
}

template <class T>
void hash_values(std::uint64_t& hash, const T* data, std::size_t count) {
  hash = core::fnv1a(reinterpret_cast<const unsigned char*>(data), count * sizeof(T), hash);
}
}  // namespace

std::uint64_t settling_input_hash(const model::GrainState& g, const std::vector<PlaneWall>& walls, const std::vector<model::KinematicDisk>& disks,
                                  double least, double damp_from, const SettlingBounds& bounds) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const auto* v : {&g.x, &g.y, &g.vx, &g.vy, &g.radius}) hash_values(hash, v->data(), v->size());
  // 3D's further values, only where there are any: a 2D settling keeps the hash it had.
  for (const auto* v : {&g.z, &g.vz})
    if (!v->empty()) hash_values(hash, v->data(), v->size());
  for (const PlaneWall& w : walls) {
    const double axis = w.axis == PlaneWall::Axis::x ? 1.0 : w.axis == PlaneWall::Axis::y ? 0.0 : 2.0;
    const double values[] = {axis, w.position, static_cast<double>(w.normal_positive), w.overlap_factor};
    hash_values(hash, values, 4);
  }
  for (const model::KinematicDisk& d : disks) {
    const double values[] = {d.x, d.y, d.vx, d.vy, d.radius};
    hash_values(hash, values, 5);
    if (!g.z.empty()) {
      const double third[] = {d.z, d.vz, static_cast<double>(d.along_z)};
      hash_values(hash, third, 3);
    }
  }
  const double times[] = {least, damp_from};
  hash_values(hash, times, 2);
  if (bounds.period_z > 0.0) hash_values(hash, &bounds.period_z, 1);
  if (bounds.period_x > 0.0 || bounds.held.size() > 0) {
    hash_values(hash, &bounds.period_x, 1);
    for (const auto* v : {&bounds.held.x, &bounds.held.y, &bounds.held.radius}) hash_values(hash, v->data(), v->size());
  }
  return hash;
}

PreparationLog::PreparationLog(std::uint64_t fingerprint, const PrepareOptions& options)
    : fingerprint_(fingerprint), options_(options), last_save_(std::chrono::steady_clock::now()) {
  if (options_.checkpoint.empty()) return;
  signals_ = std::make_unique<SignalGuard>();
  std::error_code ec;
  if (std::filesystem::is_directory(options_.checkpoint, ec))
    throw core::InvalidParameter("bed", options_.checkpoint.string() + " is a directory, not a preparation's checkpoint");
  if (!std::filesystem::exists(options_.checkpoint, ec)) return;
  const std::string file = options_.checkpoint.string();
  core::BinaryReader r(options_.checkpoint, kPreparationMagic, 1, kPreparationFileVersion);
  if (r.version() != kPreparationFileVersion) return;
  const auto print = r.get<std::uint64_t>();
  const auto revision = r.get<std::int32_t>();
  // Another bed's, or another engine's: not this preparation's to continue.
  if (print != fingerprint_ || revision != kEngineRevision) return;
  const auto stages = r.get<std::uint64_t>();
  if (stages > 64) throw core::InvalidParameter(file, "corrupted settling count");
  for (std::uint64_t i = 0; i < stages; ++i) {
    Stage s;
    s.input_hash = r.get<std::uint64_t>();
    s.settled = get_settled(r, file);
    from_file_.push_back(std::move(s));
  }
  if (r.get<std::uint8_t>() != 0) {
    const auto hash = r.get<std::uint64_t>();
    SettlingState state;
    state.grains = model::get_grains(r, file);
    model::get_grains_z(r, state.grains, file);
    state.steps = r.get<std::int64_t>();
    state.check.released_at = r.get<double>();
    state.check.check_sum = r.get<double>();
    state.check.check_samples = r.get<std::int64_t>();
    state.history = model::get_history(r, file);
    current_from_file_.emplace(hash, std::move(state));
  }
  r.expect_end();
  resumed_ = !from_file_.empty() || current_from_file_.has_value();
}

PreparationLog::~PreparationLog() = default;

std::optional<Settled> PreparationLog::begin(std::uint64_t input_hash) {
  current_hash_ = input_hash;
  under_way_.reset();
  const std::size_t index = finished_.size();
  // The checkpoint is followed only while the settlings agree with it, input for input.
  if (index < from_file_.size()) {
    if (from_file_[index].input_hash == input_hash) {
      finished_.push_back(from_file_[index]);
      return finished_.back().settled;
    }
    from_file_.clear();
    current_from_file_.reset();
  } else if (index == from_file_.size() && current_from_file_ && current_from_file_->first == input_hash) {
    under_way_ = std::move(current_from_file_->second);
    current_from_file_.reset();
  }
  return std::nullopt;
}

bool PreparationLog::piece_due() {
  if (options_.checkpoint.empty()) return false;
  ++pieces_;
  stop_ = SignalGuard::pending() != 0 || (options_.stop_after_pieces && pieces_ >= *options_.stop_after_pieces);
  return stop_ || std::chrono::duration<double>(std::chrono::steady_clock::now() - last_save_).count() > options_.checkpoint_seconds;
}

void PreparationLog::stop_or_go_on(const SettlingState& state) {
  save(&state);
  last_save_ = std::chrono::steady_clock::now();
  if (stop_) {
    const std::string why = SignalGuard::pending() != 0 ? "by signal " + std::to_string(SignalGuard::pending()) : "as asked";
    throw PreparationStopped("the bed's preparation stopped " + why + " with a checkpoint in " + options_.checkpoint.string() +
                             "; the same command continues it");
  }
}

void PreparationLog::end(const Settled& settled) {
  finished_.push_back({current_hash_, settled});
  if (!options_.checkpoint.empty()) save(nullptr);
  last_save_ = std::chrono::steady_clock::now();
}

void PreparationLog::remove() const {
  if (options_.checkpoint.empty()) return;
  std::error_code ec;
  std::filesystem::remove(options_.checkpoint, ec);
}

void PreparationLog::save(const SettlingState* current) const {
  core::BinaryWriter w(kPreparationMagic, kPreparationFileVersion);
  w.put(fingerprint_);
  w.put(static_cast<std::int32_t>(kEngineRevision));
  w.put(static_cast<std::uint64_t>(finished_.size()));
  for (const Stage& s : finished_) {
    w.put(s.input_hash);
    put_settled(w, s.settled);
  }
  w.put(static_cast<std::uint8_t>(current != nullptr));
  if (current) {
    w.put(current_hash_);
    model::put_grains(w, current->grains);
    model::put_grains_z(w, current->grains);
    w.put(static_cast<std::int64_t>(current->steps));
    w.put(current->check.released_at);
    w.put(current->check.check_sum);
    w.put(static_cast<std::int64_t>(current->check.check_samples));
    model::put_history(w, current->history);
  }
  core::write_file_atomically(options_.checkpoint, w.finish());
}

}  // namespace detail

std::filesystem::path preparation_checkpoint(const std::filesystem::path& bed_file) {
  std::filesystem::path part = bed_file;
  part += ".part";
  return part;
}

}  // namespace addedmass::dem
