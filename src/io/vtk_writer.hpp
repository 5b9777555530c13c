#pragma once
// Particle snapshots as VTK XML PolyData (.vtp, one vertex per particle with radius, velocity,
// force, material and id), and a .pvd collection so ParaView opens the whole series at once.
#include <string>
#include <vector>

#include "engine/particle_store.hpp"

namespace tamp::io {

void write_particles_vtp(const std::string& path, const engine::ParticleStore& p);

class PvdSeries {
public:
  PvdSeries() = default;
  explicit PvdSeries(std::string path) : path_(std::move(path)) {}
  void set_path(std::string path) { path_ = std::move(path); }
  // Records an entry without writing (restoring a series from a checkpoint).
  void add_entry(double time, std::string file) { entries_.emplace_back(time, std::move(file)); }
  const std::vector<std::pair<double, std::string>>& entries() const noexcept { return entries_; }
  // Records a snapshot file (a name relative to the .pvd) and rewrites the .pvd, so it is valid
  // after every snapshot.
  void add(double time, const std::string& file);

private:
  std::string path_;
  std::vector<std::pair<double, std::string>> entries_;
};

} // namespace tamp::io
