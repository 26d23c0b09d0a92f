// Links the installed addedmass::theory and checks Eq. (1) at alpha = 1/4: 39/32.
#include <addedmass/theory/closed_form.hpp>
#include <addedmass/theory/quadrature.hpp>

int main() {
  const auto field = addedmass::theory::make_exponential_field(0.25, 2);
  const auto r = addedmass::theory::integrate_cam(*field, addedmass::theory::Method::automatic);
  const double exact = 39.0 / 32.0;
  return (addedmass::theory::cam_exponential(0.25, 2) == exact && r.converged &&
          r.cam - exact < 1e-14 && exact - r.cam < 1e-14) ? 0 : 1;
}
