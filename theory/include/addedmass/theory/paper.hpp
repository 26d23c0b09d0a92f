#pragma once
// The numbers Seguin and Gondret published (Phys. Rev. E 105, 054903, 2022), each once,
// with where it stands in the paper. Everything that compares with the paper, or defaults
// to it, reads them here.
namespace addedmass::theory::paper {

// Sec. II: "rho_g ~ 6.5 m / pi d^3", the grains' mean density for equal masses m and
// diameters uniform in [0.8 d, 1.2 d]: the mean of 6 m / (pi d_i^3) is 6 <(d / d_i)^3> m /
// (pi d^3) = 6 x 1.0851 = 6.51. Not 6, which is the density of a grain of the mean diameter.
inline constexpr double kGrainDensityFactor = 6.5;
// Sec. III, Fig. 2(a): F_S = 3.3 rho g h D d at U = 0.5 m/s (Fr ~ 1.3), D = 15 d, h = 15.5 d.
inline constexpr double kSteadyDrag = 3.3;
// Sec. III, Fig. 2(b): the plateau C_Dqs ~ 1 at Fr << 1 ...
inline constexpr double kQuasistaticDrag = 1.0;
// ... the inertial law F_S = C_Di rho D d U^2 / 2 with C_Di ~ 0.8 (0.4 Fr^2 in the figure) ...
inline constexpr double kInertialDrag = 0.8;
// ... their crossover Fr_c = (2 C_Dqs / C_Di)^(1/2) ~ 1.6 ...
inline constexpr double kCrossoverFroude = 1.6;
// ... and the linear fit F_S / (rho g h D d) = 3.2 Fr - 3.3 on 2 <= Fr <= 6 (the inset).
inline constexpr double kLinearSlope = 3.2;
inline constexpr double kLinearIntercept = -3.3;
inline constexpr double kLinearFroudeMin = 2.0;
inline constexpr double kLinearFroudeMax = 6.0;
// Sec. IV, Fig. 4 inset: F_AM = (0.8 +- 0.1) rho V Gamma at D = 15 d, so C_AM = 0.8 +- 0.1.
inline constexpr double kAddedMass = 0.8;
inline constexpr double kAddedMassError = 0.1;
// Sec. IV: the ramps go from U_i = 1 m/s to U_f = 2 m/s (Fr_i ~ 2.6, Fr_f ~ 5.1) ...
inline constexpr double kRampInitialSpeed = 1.0;
inline constexpr double kRampFinalSpeed = 2.0;
// ... at Gamma from 0.9 g to 25 g in Fig. 3 (4 < Gamma <= 500 m/s^2 in Fig. 4's inset); a
// ramp's default here, in theory and in scenes alike, is Fig. 3's middle one, 12.5 g.
inline constexpr double kDefaultRampAcceleration = 125.0;
// Sec. IV: F_Si ~ 5 and F_Sf ~ 13 rho g h D d, F_Sf ~ 2.6 F_Si (U_i = 1, U_f = 2 m/s).
inline constexpr double kFinalOverInitialDrag = 2.6;
// Sec. V, from ref. [8]: lambda = D/4 + 2 d, i.e. alpha = 1/4 + 2 d/D.
inline constexpr double kDecayLengthIntercept = 0.25;
inline constexpr double kDecayLengthSlope = 2.0;

}  // namespace addedmass::theory::paper
