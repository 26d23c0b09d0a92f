#include "addedmass/dem/vtk.hpp"

#include <iomanip>
#include <sstream>

#include "addedmass/core/files.hpp"

namespace addedmass::dem {
namespace fs = std::filesystem;

std::string polydata(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& radius,
                     const std::vector<double>& vx, const std::vector<double>& vy, const std::vector<double>& z, const std::vector<double>& vz) {
  const std::size_t n = x.size();
  const auto third = [](const std::vector<double>& v, std::size_t i) { return v.empty() ? 0.0 : v[i]; };
  std::ostringstream o;
  o << std::setprecision(9);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "<PolyData>\n<Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n << "\">\n"
    << "<PointData Scalars=\"radius\" Vectors=\"velocity\">\n"
    << "<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (double r : radius) o << r << "\n";
  o << "</DataArray>\n<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) o << vx[i] << " " << vy[i] << " " << third(vz, i) << "\n";
  o << "</DataArray>\n</PointData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) o << x[i] << " " << y[i] << " " << third(z, i) << "\n";
  o << "</DataArray>\n</Points>\n<Verts>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) o << i << "\n";
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) o << i + 1 << "\n";
  o << "</DataArray>\n</Verts>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return o.str();
}

SnapshotWriter::SnapshotWriter(fs::path directory) : directory_(std::move(directory)) {}

void SnapshotWriter::write(double time, const model::GrainState& g, const model::KinematicDisk& intruder) {
  const int index = count();
  std::ostringstream number;
  number << std::setw(6) << std::setfill('0') << index;
  core::write_file_atomically(directory_ / ("grains_" + number.str() + ".vtp"), polydata(g.x, g.y, g.radius, g.vx, g.vy, g.z, g.vz));
  core::write_file_atomically(directory_ / ("intruder_" + number.str() + ".vtp"),
                                polydata({intruder.x}, {intruder.y}, {intruder.radius}, {intruder.vx}, {intruder.vy}, {intruder.z}, {intruder.vz}));
  times_.push_back(time);
  for (const char* what : {"grains", "intruder"}) {
    std::ostringstream pvd;
    pvd << std::setprecision(12) << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
    for (std::size_t i = 0; i < times_.size(); ++i) {
      std::ostringstream k;
      k << std::setw(6) << std::setfill('0') << i;
      pvd << "<DataSet timestep=\"" << times_[i] << "\" file=\"" << what << "_" << k.str() << ".vtp\"/>\n";
    }
    pvd << "</Collection>\n</VTKFile>\n";
    core::write_file_atomically(directory_ / (std::string(what) + ".pvd"), pvd.str());
  }
}

}  // namespace addedmass::dem
