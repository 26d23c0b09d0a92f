#pragma once
// Velocity fields around a body of radius R, in the form of Sec. V of the paper:
//   u/U = A_r(r) cos(theta) e_r + A_theta(r) sin(theta) e_theta.
//
// A field is described in a scale-free variable t = (r - R) / l, where l is the field's
// own length (lambda for the exponential field, R for potential flow), so that the
// integrand of C_AM varies on t ~ 1 whatever alpha is. Quadrature in raw r loses digits
// (r - R is rounded when lambda << R) and lets general-purpose rules miss a field that
// lives in a sliver of the domain (alpha = 1e-6) or far out (alpha = 1e6).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace addedmass::theory {

struct RadialAmplitudes {
  double radial;     // A_r
  double azimuthal;  // A_theta
};

class VelocityField {
 public:
  virtual ~VelocityField() = default;

  virtual std::string name() const = 0;
  // 2 (a cylinder, or the disk of a 2D layer) or 3 (a sphere).
  virtual int dimension() const = 0;
  // q = l / R: the field's length over the body radius.
  virtual double length_over_radius() const = 0;
  // A_r and A_theta at t = (r - R) / l >= 0.
  virtual RadialAmplitudes amplitudes(double t) const = 0;

  // Points t > 0 where the field is not smooth (a table's knots and its end), increasing.
  virtual std::vector<double> breakpoints() const { return {}; }
  // Some k when, between breakpoints, A_r and A_theta are polynomials of degree <= k in t
  // (an interpolated table): the integrand is then a polynomial there, and a
  // Gauss-Legendre rule of k + dim/2 + 1 nodes integrates each piece exactly.
  virtual std::optional<int> piecewise_polynomial_degree() const { return std::nullopt; }

  // Some k when A_r and A_theta are polynomials of degree <= k in t times exp(-t): then
  // |u|^2 r^(dim-1) is a polynomial times exp(-2t), and a Gauss-Laguerre rule with weight
  // exp(-2t) and enough nodes integrates it exactly.
  virtual std::optional<int> exponential_polynomial_degree() const { return std::nullopt; }
  // The polynomial factors, exp(t) * (A_r, A_theta), for such a field: evaluated directly,
  // not as a product with exp(t), which would overflow and lose exactness.
  virtual RadialAmplitudes polynomial_factors(double t) const;
};

// The paper's exponential field with lambda = alpha D, in 2D or 3D.
std::unique_ptr<VelocityField> make_exponential_field(double alpha, int dimension);

// Potential (inviscid, irrotational) flow: A_r = (R/r)^2 = A_theta in 2D;
// A_r = (R/r)^3, A_theta = (R/r)^3 / 2 for a sphere. C_AM = 1 and 1/2.
std::unique_ptr<VelocityField> make_potential_field(int dimension);

// A field given by samples of A_r and A_theta at radii r/D >= 1/2, interpolated, and
// continued beyond the last sample r_N by a declared tail.
struct FieldTable {
  enum class Tail {
    zero,         // the field vanishes beyond r_N
    exponential,  // A(r) = A(r_N) exp(-(r - r_N) / lambda_tail)
    power,        // A(r) = A(r_N) (r_N / r)^n
  };
  enum class Interpolation { linear, cspline, akima, steffen };

  int dimension = 2;
  std::vector<double> radius_over_diameter;  // r/D, strictly increasing, first >= 1/2
  std::vector<double> radial;                // A_r at those radii
  std::vector<double> azimuthal;             // A_theta at those radii
  Interpolation interpolation = Interpolation::steffen;
  Tail tail = Tail::exponential;
  double tail_length_over_diameter = 0.0;  // lambda_tail / D, for Tail::exponential
  double tail_exponent = 0.0;              // n, for Tail::power

  // Throws InvalidParameter naming the offending entry.
  void validate() const;
};

std::unique_ptr<VelocityField> make_tabulated_field(FieldTable table);

// Reads a table from a TOML file (format in README "Tabulated fields"). Throws
// InvalidParameter naming the file and the key for a missing, malformed or invalid file.
FieldTable read_field_table(const std::filesystem::path& file);
// The same from text already in memory (name is used in messages).
FieldTable parse_field_table(std::string_view text, const std::string& name);
// Writes a table in the same format (so that a sampled field can be read back).
std::string format_field_table(const FieldTable& table);

// Samples a field at n radii r/D = 1/2 + (i / (n-1)) * extent_over_diameter.
FieldTable sample_field(const VelocityField& field, int samples, double extent_over_diameter);

}  // namespace addedmass::theory
