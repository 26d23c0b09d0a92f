#pragma once
// The analyses as JSON: what `addedmass compare steady|unsteady|field|heap --json` prints and
// what the Python package returns as dicts, from one writer.
#include <nlohmann/json.hpp>
#include <span>
#include <string>

#include "addedmass/compare/analysis/bed_profile.hpp"
#include "addedmass/compare/analysis/estimators.hpp"
#include "addedmass/compare/analysis/field.hpp"

namespace addedmass::compare {

nlohmann::json to_json(const MeanEstimate& m);
nlohmann::json to_json(const SteadyForce& s);
nlohmann::json to_json(const ImpulseMeasurement& im);
// One ramp run: F_Si, F_Sf, <F>_tau, both estimators' F_AM (no "run" key).
nlohmann::json to_json(const AddedMassMeasurement& a);
nlohmann::json to_json(const ProportionalFit& f);
// The steady laws, a regime without points as null.
nlohmann::json to_json(const SteadyLaws& l);
nlohmann::json to_json(const MeasuredField& m);
nlohmann::json to_json(const BedProfile& p);
// The fits of C_AM over ramp runs, both estimators and densities: `compare unsteady`'s
// object but its "runs" list (fit_nominal, fit_measured, cam, cam_error, impulse_fit_*, ...).
nlohmann::json unsteady_fits(std::span<const AddedMassMeasurement> runs, SteadyLaw law);

}  // namespace addedmass::compare
