#pragma once
// The checkpoint of a bed's preparation (dem/src/bed_checkpoint.cpp), private to dem/.
// A preparation is a fixed sequence of settlings (the whole bed, or a tiled bed's patch,
// the intruder's block and the whole), each fully determined by the ones before it. The
// checkpoint holds the settlings already finished and the state of the one under way; a
// preparation started again from it skips the finished ones and continues the other from
// its last saved millisecond, and ends in bitwise the same bed (the engine sums each
// grain's forces in the order of its neighbours' ids, whenever its lists were built).
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "addedmass/dem/bed.hpp"
#include "addedmass/dem/engine.hpp"

namespace addedmass::dem::detail {

class SignalGuard;

struct Settled {
  model::GrainState grains;
  model::ContactHistory history;  // frictional grains' springs (their spins at rest: zero)
  double time = 0.0;
  bool settled = false;
  int contacts = 0;
};

// What a settling carries between its 1 ms chunks besides the engine's state: when the
// background damping was lifted to check the rest (< 0: still damping), and the squared rms
// speeds sampled since, summed, and their count.
struct RestCheck {
  double released_at = -1.0;
  double check_sum = 0.0;
  long check_samples = 0;
};

// One settling's state between its chunks: what it needs to go on.
struct SettlingState {
  model::GrainState grains;  // with their velocities
  long steps = 0;
  RestCheck check;
  model::ContactHistory history;
};

class PreparationLog {
 public:
  // Reads options.checkpoint if it is a checkpoint of this bed (fingerprint) by this engine
  // revision; any other is set aside (overwritten at the next save). Throws
  // InvalidParameter naming the file if it is corrupted or truncated.
  PreparationLog(std::uint64_t fingerprint, const PrepareOptions& options);
  ~PreparationLog();
  PreparationLog(const PreparationLog&) = delete;
  PreparationLog& operator=(const PreparationLog&) = delete;
  bool resumed() const { return resumed_; }

  // The settling that starts now, from `input` (its starting grains, hashed with its walls
  // and disks into `input_hash`): its result if the checkpoint holds it finished, else
  // nothing, and then `under_way` says where it stopped if it was under way.
  std::optional<Settled> begin(std::uint64_t input_hash);
  const std::optional<SettlingState>& under_way() const { return under_way_; }
  int settling() const { return static_cast<int>(finished_.size()); }  // the current one's index
  // After each 1 ms piece: saves every checkpoint_seconds of wall time, and on SIGINT,
  // SIGTERM or options.stop_after_pieces saves and throws PreparationStopped.
  template <class AnyEngine>
  void piece_done(const AnyEngine& engine, const RestCheck& check) {
    if (piece_due()) stop_or_go_on(SettlingState{engine.state(), engine.step_count(), check, engine.contact_history()});
  }
  void end(const Settled& settled);  // the settling finished: kept, and saved
  void remove() const;               // the bed is saved: the checkpoint is no longer needed

 private:
  void save(const SettlingState* current) const;
  // Counts a piece; whether its state is to be saved (a save is due, or a stop).
  bool piece_due();
  // Saves the piece's state, and throws PreparationStopped if asked to stop.
  void stop_or_go_on(const SettlingState& state);
  bool stop_ = false;
  std::uint64_t fingerprint_;
  PrepareOptions options_;
  struct Stage {
    std::uint64_t input_hash = 0;
    Settled settled;
  };
  std::vector<Stage> finished_;       // this preparation's, in order
  std::vector<Stage> from_file_;      // the checkpoint's finished settlings
  std::optional<std::pair<std::uint64_t, SettlingState>> current_from_file_;
  std::optional<SettlingState> under_way_;
  std::uint64_t current_hash_ = 0;
  bool resumed_ = false;
  long pieces_ = 0;
  std::unique_ptr<SignalGuard> signals_;  // while checkpointing: SIGINT and SIGTERM stop with a checkpoint
  std::chrono::steady_clock::time_point last_save_;
};

// What a settling's box has besides its walls and disks: a periodic x (> 0: its period [m])
// and grains held in place (EngineConfig::held).
struct SettlingBounds {
  double period_x = 0.0;
  double period_z = 0.0;  // 3D: a periodic width
  model::GrainState held;
};

// The hash a settling's input is known by in the checkpoint (the bounds count only when
// there are any, so that every other settling keeps the hash it had).
std::uint64_t settling_input_hash(const model::GrainState& grains, const std::vector<PlaneWall>& walls,
                                  const std::vector<model::KinematicDisk>& disks, double least, double damp_from,
                                  const SettlingBounds& bounds = {});

}  // namespace addedmass::dem::detail
